#!/usr/bin/env bash
# vorotet-mesh's options and outputs: each bad option exits 2 with one stderr line naming it and
# leaves no file behind; a good run writes the .vtu and TetGen's three files, whose counts agree;
# an output that cannot be written exits 3 and leaves none of them.
# Usage: mesh.sh VOROTET_MESH DATA_DIR
set -u
mesh="$1"
data="$2"
cube="$data/good/cube.off"
missing="/nonexistent/input.off"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
out="$tmp/out"
mkdir "$out"
fail=0

program="$mesh"
count=0
# shellcheck source=check.sh
source "$(dirname "${BASH_SOURCE[0]}")/check.sh"

check 2 "--thickness" shell "$missing" --thickness 0 -o "$out/s.vtu"
check 2 "--thickness" shell "$missing" --thickness -1% -o "$out/s.vtu"
check 2 "--thickness" shell "$missing" --thickness abc -o "$out/s.vtu"
check 2 "--quality" shell "$missing" --thickness 2% --quality 0.5 -o "$out/s.vtu"
check 2 "--min-dihedral" shell "$missing" --thickness 2% --min-dihedral 80 -o "$out/s.vtu"
check 2 "--max-volume" shell "$missing" --thickness 2% --max-volume -1 -o "$out/s.vtu"
check 2 "--tetgen-switches" shell "$missing" --thickness 2% --tetgen-switches 'q1;rm' \
  -o "$out/s.vtu"
check 2 "--tolerance" shell "$missing" --thickness 2% --tolerance 0 -o "$out/s.vtu"
check 2 "--threads" shell "$missing" --thickness 2% --threads -1 -o "$out/s.vtu"
check 2 ".ply" shell "$missing" --thickness 2% -o "$out/s.ply"
check 2 "--output" shell "$cube" --thickness 2%
check 2 "no such file" shell "$missing" --thickness 2% -o "$out/s.vtu"
check 3 "/nonexistent" shell "$cube" --thickness 2% -o "/nonexistent/dir/s.vtu"
check 3 "/nonexistent" shell "$cube" --thickness 2% -o "$out/s.vtu" --tetgen /nonexistent/dir/s

# A good run: the .vtu's counts are the .ele's and .node's.
if ! "$mesh" shell "$cube" --thickness 10% -o "$out/s.vtu" --tetgen "$out/s" \
  --stats "$out/s.json" --quiet; then
  echo "FAIL: vorotet-mesh shell on the cube"
  fail=1
else
  cells=$(sed -n 's/.*NumberOfCells="\([0-9]*\)".*/\1/p' "$out/s.vtu")
  points=$(sed -n 's/.*NumberOfPoints="\([0-9]*\)".*/\1/p' "$out/s.vtu")
  if [[ -z "$cells" || "$cells" -eq 0 || "$cells" != "$(head -1 "$out/s.ele" | cut -d' ' -f1)" ||
    "$points" != "$(head -1 "$out/s.node" | cut -d' ' -f1)" ]]; then
    echo "FAIL: the .vtu ($cells cells, $points points) and TetGen's files disagree"
    fail=1
  fi
  if ! grep -q '"tetrahedra": '"$cells" "$out/s.json"; then
    echo "FAIL: the stats do not count $cells tetrahedra"
    fail=1
  fi
fi
exit $fail
