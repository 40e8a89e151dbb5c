#!/usr/bin/env bash
# README command 1: set up a fresh Debian 12 machine, build in Release, and run the main job (the
# outward and inward offsets of the bundled part data/l_bracket.off, and its shell as
# tetrahedra). Outputs go to out/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
bash scripts/build.sh build -DVOROTET_BUILD_TESTS=OFF -DVOROTET_BUILD_BENCH=OFF
mkdir -p out
part=data/l_bracket.off
./build/apps/vorotet offset "$part" --distance 2% -o out/l_bracket_offset_out.ply \
  --stats out/offset_out.json
./build/apps/vorotet offset "$part" --distance=-2% -o out/l_bracket_offset_in.ply \
  --stats out/offset_in.json
./build/apps/vorotet info "$part" --stats out/info.json
# The meshing demo: the part's hollow shell, 2% thick, as tetrahedra (TetGen; docs/MESHING.md).
./build/apps/vorotet-mesh shell "$part" --thickness 2% -o out/l_bracket_shell.vtu \
  --stats out/shell.json
echo
echo "outputs:"
echo "  $here/out/l_bracket_offset_out.ply  (vorotet offset --distance 2%: outward offset, creases kept)"
echo "  $here/out/l_bracket_offset_in.ply   (vorotet offset --distance=-2%: inward offset)"
echo "  $here/out/offset_out.json, offset_in.json  (counts and timings)"
echo "  $here/out/info.json  (vorotet info: counts, bbox, defects)"
echo "  $here/out/l_bracket_shell.vtu  (vorotet-mesh shell --thickness 2%: tetrahedra, ParaView)"
echo "python: PYTHONPATH=$here/build/python python3 -c 'import vorotet'  (docs/python.md)"
