#!/usr/bin/env python3
"""Writes the malformed inputs of tests/data/bad/, one per class of defect.

tests/voronoi/test_read_scene.cpp holds the expected Status (and line or element) of each file
and fails when a file here has no expectation. Deterministic: rerunning rewrites identical
bytes. Run it from anywhere; it writes next to itself.
"""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))

V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (0, 4, 7, 3), (1, 2, 6, 5)]
TRIS = [t for a, b, c, d in QUADS for t in ((a, b, c), (a, c, d))]


def write(name, data):
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


# ---- OFF -------------------------------------------------------------------------------------
# Line numbers: "OFF" is line 1, the counts line 2, vertices lines 3-10, faces from line 11.
def off_text(verts=V, faces=TRIS, counts=None, tail=""):
    nv, nf = counts if counts else (len(verts), len(faces))
    s = "OFF\n%d %d 0\n" % (nv, nf)
    s += "".join(" ".join(str(c) for c in v) + "\n" for v in verts)
    s += "".join("%d %s\n" % (len(f), " ".join(str(i) for i in f)) for f in faces)
    return s + tail


def off_files():
    write("empty.off", b"")
    write("comments_only.off", "# nothing but a comment\n\n   \n# and another\n")
    full = off_text()
    # Cut in the middle of face 8's line (line 19): "3 0 4 7" becomes "3 0 4".
    cut = full.index("3 0 4 7\n") + len("3 0 4")
    write("truncated.off", full[:cut])
    write("too_few_faces.off", off_text(counts=(8, 14)))       # 12 faces present: ends at line 23
    write("trailing_garbage.off", off_text(tail="3 0 1 2\n"))  # a 13th face at line 23
    write("huge_count.off", off_text(counts=(8, 10**10)))      # a 10 G-face claim, line 2
    write("index_out_of_range.off", off_text(faces=TRIS[:4] + [(0, 1, 8)] + TRIS[5:]))  # line 15
    write("negative_index.off", off_text(faces=TRIS[:2] + [(0, -1, 2)] + TRIS[3:]))    # line 13
    verts = list(V)
    verts[3] = ("nan", 1, 0)  # line 6
    write("nan.off", off_text(verts=verts))
    verts = list(V)
    verts[5] = (1, "-inf", 1)  # line 8
    write("inf.off", off_text(verts=verts))
    write("two_corner_face.off", off_text(faces=TRIS[:6] + [(0, 1)] + TRIS[7:]))  # line 17
    verts = list(V)
    verts[1] = (1, "0.5x", 0)  # line 4
    write("bad_number.off", off_text(verts=verts))
    write("binary.off", "OFF BINARY\n8 12 0\n" + "\0" * 64)
    write("homogeneous.off", "4OFF\n1 0 0\n0 0 0 1\n")
    write("no_faces.off", off_text(faces=[]))
    write("readme.off", "Vorotet\n=======\n\nThis is a README, not a mesh.\n")
    rng = random.Random(1)
    write("garbage.off", bytes(rng.randrange(256) for _ in range(1000)))


# ---- OBJ -------------------------------------------------------------------------------------
def obj_text(faces, verts=V, extra=""):
    s = "# cube\n"  # line 1; vertices lines 2-9; faces from line 10
    s += "".join("v " + " ".join(str(c) for c in v) + "\n" for v in verts)
    s += extra
    s += "".join("f " + " ".join(str(i) for i in f) + "\n" for f in faces)
    return s


def one_based(faces):
    return [tuple(i + 1 for i in f) for f in faces]


def obj_files():
    write("empty.obj", b"")
    f = one_based(QUADS)
    write("index_out_of_range.obj", obj_text(f[:3] + [(1, 2, 9)] + f[4:]))       # line 13
    write("index_zero.obj", obj_text(f[:1] + [(0, 1, 2)] + f[2:]))               # line 11
    write("negative_index_too_far.obj", obj_text(f[:5] + [(-1, -2, -9)]))        # line 15
    verts = list(V)
    verts[6] = (1, 1, "inf")  # line 8
    write("inf.obj", obj_text(f, verts=verts))
    write("two_corner_face.obj", obj_text(f[:2] + [(1, 2)] + f[3:]))             # line 12
    write("bad_corner.obj", obj_text(f[:4] + [(1, "2/x", 3)] + f[5:]))           # line 14
    write("vertices_only.obj", obj_text([]))
    write("readme.obj",
          "Vorotet reads meshes.\n\nUsage: vorotet info FILE\n# the end\n")
    rng = random.Random(2)
    write("garbage.obj", bytes(rng.randrange(256) for _ in range(1000)))


# ---- STL -------------------------------------------------------------------------------------
def stl_binary(tris=TRIS, count=None, coords=None):
    data = b"binary cube".ljust(80, b" ") + struct.pack("<I", len(tris) if count is None else count)
    for k, t in enumerate(tris):
        data += struct.pack("<3f", 0, 0, 0)
        for j, i in enumerate(t):
            c = coords(k, j, V[i]) if coords else V[i]
            data += struct.pack("<3f", *c)
        data += b"\0\0"
    return data


def stl_ascii(tris=TRIS, loop_extra=None, tail="endsolid cube\n", vertex=None):
    s = "solid cube\n"  # facet k starts at line 2 + 7 k
    for k, t in enumerate(tris):
        s += "facet normal 0 0 0\nouter loop\n"
        for j, i in enumerate(t):
            s += "vertex %s %s %s\n" % (vertex(k, j, V[i]) if vertex else V[i])
        if loop_extra and k == loop_extra[0]:
            s += loop_extra[1]
        s += "endloop\nendfacet\n"
    return s + tail


def stl_files():
    write("empty.stl", b"")
    full = stl_binary()
    write("truncated_binary.stl", full[:84 + 50 * 7 + 20])   # ends inside triangle 7
    write("trailing_bytes.stl", full + b"\0" * 10)
    write("huge_count.stl", stl_binary(count=200_000_000))    # 10 GB claimed, 12 present
    nan = struct.unpack("<f", b"\x00\x00\xc0\x7f")[0]
    write("nan_binary.stl",
          stl_binary(coords=lambda k, j, v: (v[0], nan, v[2]) if (k, j) == (4, 1) else v))
    write("inf_ascii.stl",  # facet 2 (line 16), its corner 0 on line 18
          stl_ascii(vertex=lambda k, j, v: ("inf", v[1], v[2]) if (k, j) == (2, 0) else v))
    write("four_vertices.stl", stl_ascii(loop_extra=(3, "vertex 1 1 1\n")))   # line 28
    write("truncated_ascii.stl", stl_ascii(tail=""))          # no endsolid
    write("readme.stl", "This is not an STL file at all, it is a note.\n")
    rng = random.Random(3)
    write("garbage.stl", bytes(rng.randrange(256) for _ in range(1000)))


# ---- PLY -------------------------------------------------------------------------------------
# Ascii line numbers: header lines 1-10 ("ply" .. "end_header"), vertices 11-18, faces 19-30.
def ply_header(fmt, nv=8, nf=12, xtype="float", vertex_props=None, face_prop=None):
    h = "ply\nformat %s 1.0\n" % fmt
    h += "element vertex %d\n" % nv
    h += vertex_props if vertex_props else (
        "property %s x\nproperty %s y\nproperty %s z\n" % (xtype, xtype, xtype))
    h += "element face %d\n" % nf
    h += face_prop if face_prop else "property list uchar int vertex_indices\n"
    h += "comment end\nend_header\n"
    return h


def ply_ascii(verts=V, faces=TRIS, tail="", **kw):
    s = ply_header("ascii", nv=kw.pop("nv", len(verts)), nf=kw.pop("nf", len(faces)), **kw)
    s += "".join(" ".join(str(c) for c in v) + "\n" for v in verts)
    s += "".join("%d %s\n" % (len(f), " ".join(str(i) for i in f)) for f in faces)
    return s + tail


def ply_binary(verts=V, faces=TRIS, nv=None, nf=None, tail=b""):
    h = ply_header("binary_little_endian", nv=len(verts) if nv is None else nv,
                   nf=len(faces) if nf is None else nf).encode()
    d = b"".join(struct.pack("<3f", *v) for v in verts)
    d += b"".join(struct.pack("<B%di" % len(f), len(f), *f) for f in faces)
    return h + d + tail


def ply_files():
    write("empty.ply", b"")
    full = ply_ascii()
    cut = full.index("3 0 4 7\n") + len("3 0 4")              # face 8, line 27
    write("truncated_ascii.ply", full[:cut])
    b = ply_binary()
    header_len = len(ply_header("binary_little_endian"))
    write("truncated_binary.ply", b[:header_len + 96 + 13 * 7 + 3])  # inside face 7
    write("truncated_binary_vertices.ply", b[:header_len + 12 * 5 + 2])  # inside vertex 5
    write("trailing_garbage.ply", ply_ascii(tail="3 0 1 2\n"))  # line 31
    write("trailing_bytes.ply", ply_binary(tail=b"\x01\x02\x03"))
    write("too_few_faces.ply", ply_ascii(nf=13))                 # ends after line 30
    write("huge_count.ply", ply_binary(nv=1_000_000_000))        # vertex element: header line 3
    write("huge_count_ascii.ply", ply_ascii(nf=10**12))          # face element: header line 7
    write("index_out_of_range.ply", ply_ascii(faces=TRIS[:3] + [(0, 1, 8)] + TRIS[4:]))  # line 22
    write("negative_index.ply", ply_binary(faces=TRIS[:6] + [(0, -1, 2)] + TRIS[7:]))   # face 6
    verts = list(V)
    verts[2] = (1, "nan", 0)                                     # line 13
    write("nan.ply", ply_ascii(verts=verts))
    nan = struct.unpack("<f", b"\x00\x00\xc0\x7f")[0]
    verts = list(V)
    verts[6] = (nan, 1, 1)
    write("nan_binary.ply", ply_binary(verts=verts))             # vertex 6
    write("float128.ply", ply_ascii(xtype="float128"))           # header line 4
    write("float_indices.ply",
          ply_ascii(face_prop="property list uchar float vertex_indices\n"))  # header line 7
    write("list_x.ply", ply_ascii(vertex_props="property list uchar float x\n"
                                  "property float y\nproperty float z\n"))    # element line 3
    write("scalar_indices.ply", ply_ascii(face_prop="property int vertex_indices\n"))  # line 7
    write("missing_z.ply",
          ply_ascii(vertex_props="property float x\nproperty float y\n", verts=[v[:2] for v in V]))
    write("two_corner_face.ply", ply_ascii(faces=TRIS[:9] + [(0, 1)] + TRIS[10:]))  # line 28
    write("bad_number.ply", ply_ascii(verts=V[:4] + [(0, "O", 1)] + V[5:]))        # line 15
    write("middle_endian.ply", ply_ascii().replace("format ascii", "format binary_middle_endian"))
    # A PNG renamed .ply: signature, IHDR of a 1x1 image, IEND.
    png = b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + struct.pack(">IIBBBBB", 1, 1, 8, 6, 0, 0, 0)
    png += b"\x1f\x15\xc4\x89" + struct.pack(">I", 0) + b"IEND\xaeB`\x82"
    write("png.ply", png)
    rng = random.Random(4)
    write("garbage.ply", bytes(rng.randrange(256) for _ in range(1000)))


def lying_count_files():
    # Counts that the remaining bytes could hold at their smallest, but that lie: the cube then
    # blank lines (or filler bytes) claiming about one face per two bytes (ascii) or per byte
    # (binary). The readers used to reserve 18x (ascii) and 25x (binary PLY) the file's size
    # for them; now at most what the smallest valid records would fill (fuzz_read_*'s budget).
    blanks = "\n" * 2000
    write("lying_count_blanks.off", off_text(counts=(8, (144 + len(blanks)) // 2 - 8), tail=blanks))
    write("lying_count_blanks.ply", ply_ascii(nf=(96 + len(blanks)) // 2, tail=blanks))
    filler = b"\x7f" * 4000  # faces of 127 corners that end cut short
    body = ply_binary(tail=filler)
    header_len = len(ply_header("binary_little_endian"))
    write("lying_count_binary.ply", ply_binary(nf=len(body) - header_len - 96, tail=filler))


def other_files():
    write("mesh.xyz", "0 0 0\n1 0 0\n0 1 0\n")


off_files()
obj_files()
stl_files()
ply_files()
lying_count_files()
other_files()
