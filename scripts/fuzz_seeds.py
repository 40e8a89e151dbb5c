#!/usr/bin/env python3
"""Builds the seed corpora of the fuzz targets (scripts/fuzz.sh; docs/RELIABILITY.md).

Usage: scripts/fuzz_seeds.py OUT_DIR [--max-bytes N]

Writes OUT_DIR/<target>/ for fuzz_read_off, fuzz_read_obj, fuzz_read_stl, fuzz_read_ply and
fuzz_scene from: the CGAL demo meshes (data/cgal/*.off) of at most N bytes (default 16384) for
the OFF reader; the smallest 12 of them converted to OBJ, STL (ascii, binary) and PLY (ascii,
binary little and big endian) for the other readers; tests/data/good and tests/data/bad by
extension. fuzz_scene takes every seed with its format byte in front (0 OFF, 1 OBJ, 2 STL,
3 PLY; +4 welds at 1e-3). Deterministic; nothing here is committed.
"""
import argparse
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FORMATS = ["off", "obj", "stl", "ply"]


def parse_off(text):
    """A tolerant OFF parse (comments, color prefixes); None when it is not a plain OFF."""
    tokens = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].split()
        if line:
            tokens.append(line)
    if not tokens or not tokens[0][0].endswith("OFF"):
        return None
    head = tokens[0][1:] or tokens[1]
    rows = tokens[1:] if tokens[0][1:] else tokens[2:]
    try:
        nv, nf = int(head[0]), int(head[1])
        verts = [tuple(float(x) for x in r[:3]) for r in rows[:nv]]
        faces = [tuple(int(i) for i in r[1:1 + int(r[0])]) for r in rows[nv:nv + nf]]
    except (ValueError, IndexError):
        return None
    if len(verts) != nv or len(faces) != nf:
        return None
    return verts, faces


def fan(faces):
    return [(f[0], f[k], f[k + 1]) for f in faces for k in range(1, len(f) - 1)]


def to_obj(verts, faces):
    s = "# converted from a CGAL demo mesh\no part\n"
    s += "".join("v %r %r %r\n" % v for v in verts)
    s += "".join("f %s\n" % " ".join(str(i + 1) for i in f) for f in faces)
    return s.encode()


def to_stl_ascii(verts, faces):
    s = "solid part\n"
    for t in fan(faces):
        s += "facet normal 0 0 0\nouter loop\n"
        s += "".join("vertex %r %r %r\n" % verts[i] for i in t)
        s += "endloop\nendfacet\n"
    return (s + "endsolid part\n").encode()


def to_stl_binary(verts, faces):
    tris = fan(faces)
    out = b"solid binary seed".ljust(80, b" ") + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<3f", 0, 0, 0)
        for i in t:
            out += struct.pack("<3f", *verts[i])
        out += b"\0\0"
    return out


def ply_header(fmt, nv, nf):
    return ("ply\nformat %s 1.0\ncomment fuzz seed\nelement vertex %d\nproperty float x\n"
            "property float y\nproperty float z\nelement face %d\n"
            "property list uchar int vertex_indices\nend_header\n" % (fmt, nv, nf)).encode()


def to_ply_ascii(verts, faces):
    s = "".join("%r %r %r\n" % v for v in verts)
    s += "".join("%d %s\n" % (len(f), " ".join(map(str, f))) for f in faces)
    return ply_header("ascii", len(verts), len(faces)) + s.encode()


def to_ply_binary(verts, faces, big):
    e = ">" if big else "<"
    out = ply_header("binary_big_endian" if big else "binary_little_endian", len(verts),
                     len(faces))
    for v in verts:
        out += struct.pack(e + "3f", *v)
    for f in faces:
        out += struct.pack(e + "B%di" % len(f), len(f), *f)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--max-bytes", type=int, default=16384)
    args = ap.parse_args()
    seeds = {f: {} for f in FORMATS}  # format -> name -> bytes

    cgal = os.path.join(ROOT, "data", "cgal")
    meshes = []
    if os.path.isdir(cgal):
        for name in sorted(os.listdir(cgal)):
            path = os.path.join(cgal, name)
            size = os.path.getsize(path)
            if name.endswith(".off") and size <= args.max_bytes:
                data = open(path, "rb").read()
                seeds["off"]["cgal_" + name] = data
                meshes.append((size, name, data))
    else:
        print("fuzz_seeds: no data/cgal (run scripts/setup.sh); using the test files only",
              file=sys.stderr)
    converted = 0
    for size, name, data in sorted(meshes):
        if converted == 12:
            break
        parsed = parse_off(data.decode("latin-1"))
        if parsed is None or not parsed[1] or any(len(f) < 3 for f in parsed[1]):
            continue
        verts, faces = parsed
        if any(i < 0 or i >= len(verts) for f in faces for i in f):
            continue
        stem = "cgal_" + name[:-4]
        seeds["obj"][stem + ".obj"] = to_obj(verts, faces)
        seeds["stl"][stem + "_ascii.stl"] = to_stl_ascii(verts, faces)
        seeds["stl"][stem + "_binary.stl"] = to_stl_binary(verts, faces)
        seeds["ply"][stem + "_ascii.ply"] = to_ply_ascii(verts, faces)
        seeds["ply"][stem + "_le.ply"] = to_ply_binary(verts, faces, big=False)
        seeds["ply"][stem + "_be.ply"] = to_ply_binary(verts, faces, big=True)
        converted += 1

    for sub in ("good", "bad"):
        d = os.path.join(ROOT, "tests", "data", sub)
        for name in sorted(os.listdir(d)):
            ext = os.path.splitext(name)[1][1:].lower()
            if ext in seeds:
                seeds[ext][sub + "_" + name] = open(os.path.join(d, name), "rb").read()

    for i, fmt in enumerate(FORMATS):
        for target, prefix in (("fuzz_read_" + fmt, None), ("fuzz_scene", i)):
            d = os.path.join(args.out, target)
            os.makedirs(d, exist_ok=True)
            for name, data in seeds[fmt].items():
                if prefix is None:
                    open(os.path.join(d, name), "wb").write(data)
                else:
                    for weld in (0, 4):
                        with open(os.path.join(d, "%d_%s" % (prefix + weld, name)), "wb") as f:
                            f.write(bytes([prefix + weld]) + data)
    print("fuzz_seeds: %s (%s)" % (args.out, ", ".join(
        "%s %d" % (f, len(seeds[f])) for f in FORMATS)), file=sys.stderr)


if __name__ == "__main__":
    main()
