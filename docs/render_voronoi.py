#!/usr/bin/python3
"""Render a Voronoi sheet PLY written by `vorotet voronoi` to a PNG, offscreen.

Uses matplotlib's Agg backend and mpl_toolkits.mplot3d (Debian: `apt-get install
python3-matplotlib`, which brings python3-numpy). A docs tool only: nothing in the build or the
tests needs it.

    docs/render_voronoi.py SHEETS.ply -o OUT.png [--mesh IN.off ...] [--edges EDGES.ply]
        [--max-distance D] [--clip x<0] [--exact-only] [--mark-fallback]
        [--elev 25 --azim -60] [--zoom 1.35] [--title T]

Triangles are coloured by their generator pair (site_a, site_b): one hue per pair, spread by
the golden ratio so neighbouring pairs differ (or --color distance / kinds), shaded by a head
light (two-sided). Triangles
from fall-back cells can be drawn darker (--mark-fallback). Input meshes (OFF) are drawn in
translucent grey, Voronoi edges (the --edges PLY) as black lines.

The PLY reader is a small binary little-endian PLY 1.0 reader for what our writer emits:
scalar properties of fixed size, `list uchar int` (or `list int int`) face indices, and
an optional `edge` element. ASCII PLY is read too.
"""
import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection  # noqa: E402

PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}


def read_ply(path):
    """Returns {element: {property: numpy array}}; a face list property gives a list of arrays
    (or an (n, k) array when every face has k corners)."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        raise ValueError(f"{path}: not a PLY file")
    header = data[:end].decode("ascii").splitlines()
    body = data[end + len(b"end_header\n"):]
    fmt = None
    elements = []  # (name, count, [(prop, type) or (prop, ("list", count_type, item_type))])
    for line in header[1:]:
        tok = line.split()
        if not tok or tok[0] in ("comment", "obj_info"):
            continue
        if tok[0] == "format":
            fmt = tok[1]
        elif tok[0] == "element":
            elements.append((tok[1], int(tok[2]), []))
        elif tok[0] == "property":
            if tok[1] == "list":
                elements[-1][2].append((tok[4], ("list", tok[2], tok[3])))
            else:
                elements[-1][2].append((tok[2], tok[1]))
    if fmt == "ascii":
        return _read_ascii(elements, body.decode("ascii").split())
    if fmt != "binary_little_endian":
        raise ValueError(f"{path}: PLY format {fmt} is not supported")
    out = {}
    pos = 0
    for name, count, props in elements:
        lists = [p for p in props if isinstance(p[1], tuple)]
        if not lists:
            dt = np.dtype([(p, "<" + PLY_TYPES[t]) for p, t in props])
            arr = np.frombuffer(body, dtype=dt, count=count, offset=pos)
            pos += dt.itemsize * count
            out[name] = {p: arr[p] for p, _ in props}
            continue
        if len(lists) != 1 or props[0] is not lists[0]:
            raise ValueError(f"{path}: element {name}: one leading list property expected")
        _, (_, ct, it) = lists[0]
        rest = props[1:]
        ct_size = np.dtype(PLY_TYPES[ct]).itemsize
        k = int(np.frombuffer(body, dtype="<" + PLY_TYPES[ct], count=1, offset=pos)[0]) if count else 3
        dt = np.dtype([("n", "<" + PLY_TYPES[ct]), ("v", "<" + PLY_TYPES[it], (k,))] +
                      [(p, "<" + PLY_TYPES[t]) for p, t in rest])
        arr = np.frombuffer(body, dtype=dt, count=count, offset=pos)
        if count and np.all(arr["n"] == k):
            pos += dt.itemsize * count
            res = {lists[0][0]: arr["v"].astype(np.int64)}
            res.update({p: arr[p] for p, _ in rest})
            out[name] = res
            continue
        # Mixed corner counts: element by element.
        item = np.dtype("<" + PLY_TYPES[it])
        polys, cols = [], {p: [] for p, _ in rest}
        for _ in range(count):
            n = int(np.frombuffer(body, dtype="<" + PLY_TYPES[ct], count=1, offset=pos)[0])
            pos += ct_size
            polys.append(np.frombuffer(body, dtype=item, count=n, offset=pos).astype(np.int64))
            pos += item.itemsize * n
            for p, t in rest:
                d = np.dtype("<" + PLY_TYPES[t])
                cols[p].append(np.frombuffer(body, dtype=d, count=1, offset=pos)[0])
                pos += d.itemsize
        res = {lists[0][0]: polys}
        res.update({p: np.array(v) for p, v in cols.items()})
        out[name] = res
    return out


def _read_ascii(elements, tokens):
    out, pos = {}, 0
    for name, count, props in elements:
        cols = {p: [] for p, _ in props}
        for _ in range(count):
            for p, t in props:
                if isinstance(t, tuple):
                    n = int(tokens[pos])
                    cols[p].append(np.array([int(x) for x in tokens[pos + 1:pos + 1 + n]]))
                    pos += 1 + n
                else:
                    cols[p].append(float(tokens[pos]))
                    pos += 1
        out[name] = {p: (v if isinstance(props[i][1], tuple) else np.array(v))
                     for i, (p, v) in enumerate(cols.items())}
    return out


def read_off(path):
    tokens = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0]
            tokens.extend(line.split())
    if tokens[0] != "OFF":
        raise ValueError(f"{path}: not an OFF file")
    nv, nf = int(tokens[1]), int(tokens[2])
    pos = 4
    verts = np.array(tokens[pos:pos + 3 * nv], dtype=float).reshape(nv, 3)
    pos += 3 * nv
    tris = []
    for _ in range(nf):
        n = int(tokens[pos])
        idx = [int(x) for x in tokens[pos + 1:pos + 1 + n]]
        pos += 1 + n
        tris.extend([idx[0], idx[i], idx[i + 1]] for i in range(1, n - 1))
    return verts, np.array(tris, dtype=np.int64)


def pair_colors(a, b):
    """One colour per generator pair: hue from the golden-ratio sequence of a pair hash."""
    h = (a.astype(np.uint64) * np.uint64(2654435761) + b.astype(np.uint64) * np.uint64(40503))
    h = (h % np.uint64(1 << 20)).astype(np.float64)
    hue = np.mod(h * 0.6180339887498949, 1.0)
    sat = 0.55 + 0.3 * np.mod(h * 0.37, 1.0)
    return matplotlib.colors.hsv_to_rgb(np.stack([hue, sat, np.full_like(hue, 0.95)], axis=1))


def shade(colors, tri_xyz, view_dir):
    n = np.cross(tri_xyz[:, 1] - tri_xyz[:, 0], tri_xyz[:, 2] - tri_xyz[:, 0])
    norm = np.linalg.norm(n, axis=1)
    norm[norm == 0] = 1.0
    lam = np.abs((n / norm[:, None]) @ view_dir)
    return np.clip(colors * (0.35 + 0.65 * lam)[:, None], 0.0, 1.0)


def parse_clip(text):
    for op in ("<", ">"):
        if op in text:
            axis, value = text.split(op, 1)
            axis = axis.strip().lower()
            if axis not in ("x", "y", "z"):
                break
            return "xyz".index(axis), op, float(value)
    raise argparse.ArgumentTypeError(f"--clip wants AXIS<VALUE or AXIS>VALUE, got {text!r}")


def keep_clip(points, clips):
    keep = np.ones(len(points), dtype=bool)
    for axis, op, value in clips:
        keep &= points[:, axis] < value if op == "<" else points[:, axis] > value
    return keep


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sheets", help="sheet PLY from `vorotet voronoi -o`")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    ap.add_argument("--mesh", action="append", default=[], help="input mesh (OFF) to draw in grey")
    ap.add_argument("--edges", help="edge PLY from `vorotet voronoi --edges` (black lines)")
    ap.add_argument("--max-distance", type=float,
                    help="drop triangles with a corner farther than this from its generators")
    ap.add_argument("--clip", type=parse_clip, action="append", default=[],
                    help="keep triangles whose corners all satisfy AXIS<VALUE (or >); repeatable")
    ap.add_argument("--exact-only", action="store_true", help="drop fall-back triangles")
    ap.add_argument("--mark-fallback", action="store_true", help="draw fall-back triangles darker")
    ap.add_argument("--color", choices=("pair", "distance", "kinds"), default="pair",
                    help="colour by generator pair (default), by distance to the generators "
                    "(viridis), or by the kinds of the two generators")
    ap.add_argument("--alpha", type=float, default=0.85, help="sheet opacity")
    ap.add_argument("--elev", type=float, default=25.0)
    ap.add_argument("--azim", type=float, default=-60.0)
    ap.add_argument("--size", type=float, default=7.0, help="figure size in inches")
    ap.add_argument("--dpi", type=int, default=110)
    ap.add_argument("--zoom", type=float, default=1.35, help="zoom of the 3D axes box")
    ap.add_argument("--title", default="")
    args = ap.parse_args(argv)

    ply = read_ply(args.sheets)
    v = ply["vertex"]
    pts = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(float)
    face = ply.get("face", {"vertex_indices": np.zeros((0, 3), dtype=np.int64)})
    tris = face["vertex_indices"]
    if isinstance(tris, list):
        tris = np.array([t[:3] for t in tris], dtype=np.int64)
    keep = np.ones(len(tris), dtype=bool)
    if args.max_distance is not None and "distance" in v:
        keep &= np.all(v["distance"][tris] <= args.max_distance, axis=1)
    if args.clip:
        keep &= np.all(keep_clip(pts, args.clip)[tris], axis=1)
    if args.exact_only and "fallback" in face:
        keep &= face["fallback"] == 0
    sel = np.nonzero(keep)[0]
    tri_xyz = pts[tris[sel]]

    el, az = math.radians(args.elev), math.radians(args.azim)
    view_dir = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    if args.color == "distance" and "distance" in v:
        d = v["distance"][tris[sel]].mean(axis=1) if len(sel) else np.zeros(0)
        top = float(d.max()) if len(d) else 1.0
        colors = plt.get_cmap("viridis")(d / (top if top > 0 else 1.0))[:, :3]
    elif args.color == "kinds" and "kind_a" in face:
        # 0 vertex, 1 edge, 2 face (voronoi::SiteKind): one colour per unordered kind pair.
        ka, kb = face["kind_a"][sel].astype(int), face["kind_b"][sel].astype(int)
        table = np.array([[0.85, 0.3, 0.3], [0.9, 0.6, 0.2], [0.6, 0.4, 0.8],
                          [0.95, 0.85, 0.3], [0.3, 0.7, 0.4], [0.35, 0.6, 0.9]])
        lo_k, hi_k = np.minimum(ka, kb), np.maximum(ka, kb)
        colors = table[np.clip(lo_k * 3 - lo_k * (lo_k - 1) // 2 + (hi_k - lo_k), 0, 5)]
    elif "site_a" in face:
        colors = pair_colors(face["site_a"][sel], face["site_b"][sel])
    else:
        colors = np.tile([0.4, 0.6, 0.9], (len(sel), 1))
    if args.mark_fallback and "fallback" in face:
        colors[face["fallback"][sel] != 0] *= 0.45
    colors = shade(colors, tri_xyz, view_dir) if len(sel) else colors

    fig = plt.figure(figsize=(args.size, args.size), dpi=args.dpi)
    ax = fig.add_subplot(projection="3d")
    ax.view_init(elev=args.elev, azim=args.azim)
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    if len(sel):
        rgba = np.concatenate([colors, np.full((len(sel), 1), args.alpha)], axis=1)
        ax.add_collection3d(Poly3DCollection(tri_xyz, facecolors=rgba, edgecolors="none",
                                             linewidths=0))
        lo = np.minimum(lo, tri_xyz.reshape(-1, 3).min(axis=0))
        hi = np.maximum(hi, tri_xyz.reshape(-1, 3).max(axis=0))
    for path in args.mesh:
        mv, mt = read_off(path)
        mxyz = mv[mt]
        if args.clip:
            mxyz = mxyz[np.all(keep_clip(mv, args.clip)[mt], axis=1)]
        grey = shade(np.tile([0.7, 0.7, 0.72], (len(mxyz), 1)), mxyz, view_dir)
        rgba = np.concatenate([grey, np.full((len(mxyz), 1), 0.55)], axis=1)
        ax.add_collection3d(Poly3DCollection(mxyz, facecolors=rgba, edgecolors=(0.3, 0.3, 0.3, 0.4),
                                             linewidths=0.2))
        lo = np.minimum(lo, mv.min(axis=0))
        hi = np.maximum(hi, mv.max(axis=0))
    if args.edges:
        e = read_ply(args.edges)
        ev = e["vertex"]
        epts = np.stack([ev["x"], ev["y"], ev["z"]], axis=1).astype(float)
        if "edge" in e:
            seg = np.stack([e["edge"]["vertex1"], e["edge"]["vertex2"]], axis=1).astype(np.int64)
            ok = np.ones(len(seg), dtype=bool)
            if args.max_distance is not None and "distance" in v and len(v["distance"]) == len(epts):
                ok &= np.all(v["distance"][seg] <= args.max_distance, axis=1)
            if args.clip:
                ok &= np.all(keep_clip(epts, args.clip)[seg], axis=1)
            ax.add_collection3d(Line3DCollection(epts[seg[ok]], colors="k", linewidths=0.6))
    if not np.all(np.isfinite(lo)):
        lo, hi = np.zeros(3), np.ones(3)
    c, r = 0.5 * (lo + hi), 0.5 * float(np.max(hi - lo))
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1), zoom=args.zoom)
    ax.set_axis_off()
    if args.title:
        ax.set_title(args.title)
    fig.savefig(args.output, bbox_inches="tight", pad_inches=0.05)
    print(f"{args.output}: {len(sel)} of {len(tris)} triangles drawn", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
