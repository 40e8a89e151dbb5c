#!/usr/bin/env bash
# Writes the hand-made OFF files of docs/defects.md, one defect class each, into OUT_DIR.
# Usage: scripts/defect_examples.sh OUT_DIR
set -eu
[[ $# -eq 1 ]] || { echo "usage: $0 OUT_DIR" >&2; exit 2; }
mkdir -p "$1"
cd "$1"
# The unit tetrahedron (0,0,0) (1,0,0) (0,1,0) (0,0,1), faces outward.
tet='0 0 0
1 0 0
0 1 0
0 0 1'
faces='3 0 2 1
3 0 1 3
3 1 2 3
3 0 3 2'
printf "OFF\n4 4 0\n$tet\n$faces\n" >tet.off
# + a triangle with three distinct collinear corners and one with a repeated corner.
printf "OFF\n5 6 0\n$tet\n0.5 0 0\n$faces\n3 0 4 1\n3 0 0 1\n" >degenerate.off
# + a copy of face 1; + face 1 reversed.
printf "OFF\n4 5 0\n$tet\n$faces\n3 0 1 3\n" >duplicate_face.off
printf "OFF\n4 5 0\n$tet\n$faces\n3 0 3 1\n" >opposite_face.off
# Face 3 missing.
printf "OFF\n4 3 0\n$tet\n3 0 2 1\n3 0 1 3\n3 1 2 3\n" >open.off
# Face 0 reversed; every face reversed.
printf "OFF\n4 4 0\n$tet\n3 0 1 2\n3 0 1 3\n3 1 2 3\n3 0 3 2\n" >flipped.off
printf "OFF\n4 4 0\n$tet\n3 0 1 2\n3 0 3 1\n3 1 3 2\n3 0 2 3\n" >inside_out.off
# Three triangles on the edge (0,0,0)-(1,0,0).
printf "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n" >nm_edge.off
# Two tetrahedra sharing the vertex (0,0,0).
printf "OFF\n7 8 0\n$tet\n-1 0 0\n0 -1 0\n0 0 -1\n$faces\n3 0 5 4\n3 0 4 6\n3 4 5 6\n3 0 6 5\n" \
  >nm_vertex.off
# One triangle on the edge (0,0)-(2,0); the two below it are split at (1,0).
printf "OFF\n5 3 0\n0 0 0\n2 0 0\n1 1 0\n1 -1 0\n1 0 0\n3 0 1 2\n3 0 3 4\n3 4 3 1\n" >t_junction.off
# The apex written twice, 1e-9 apart; face 2 uses the copy.
printf "OFF\n5 4 0\n$tet\n0 0 1.000000001\n3 0 2 1\n3 0 1 3\n3 1 2 4\n3 0 3 2\n" >near_duplicate.off
# + a triangle piercing the tetrahedron.
printf "OFF\n7 5 0\n$tet\n0.2 0.2 -1\n0.3 0.2 2\n0.2 0.3 2\n$faces\n3 4 5 6\n" >self_intersecting.off
# A tetrahedron (legs 0.4, faces inward: a void) inside a larger one, one object.
printf "OFF\n8 8 0\n-1 -1 -1\n4 -1 -1\n-1 4 -1\n-1 -1 4\n0.1 0.1 0.1\n0.5 0.1 0.1\n0.1 0.5 0.1\n0.1 0.1 0.5\n$faces\n3 4 5 6\n3 4 7 5\n3 5 7 6\n3 4 6 7\n" \
  >nested.off
# Unit tetrahedra at the origin and at x = 1e15; at x = 1000.
printf "OFF\n8 8 0\n$tet\n1e15 0 0\n1000000000000001 0 0\n1e15 1 0\n1e15 0 1\n$faces\n3 4 6 5\n3 4 5 7\n3 5 6 7\n3 4 7 6\n" \
  >huge_tiny.off
printf "OFF\n8 8 0\n$tet\n1000 0 0\n1001 0 0\n1000 1 0\n1000 0 1\n$faces\n3 4 6 5\n3 4 5 7\n3 5 6 7\n3 4 7 6\n" \
  >far_apart.off
printf "OFF\n4 4 0\n0 0 0\n1 0 0\nnan 1 0\n0 0 1\n$faces\n" >nan.off
: >empty.off
