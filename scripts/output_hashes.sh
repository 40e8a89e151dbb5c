#!/usr/bin/env bash
# The fixed output set of a refactoring (issue #21): run it before and after, the hashes must
# match byte for byte. Usage: scripts/output_hashes.sh BUILD_DIR [OUT_DIR]
# Offsets of data/l_bracket.off at +-2% and of fandisk at +1%, the medial Voronoi sheets and
# edges of l_bracket and of the generated bracket (tests/shapes/parts.cpp, written by
# bench_voronoi --write-inputs when the benchmarks are built), the unsigned and signed distance
# fields of fandisk at 64, and the convex medial axis of a unit cube. About a minute.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "$1" && pwd)"
out="${2:-$(mktemp -d)}"
mkdir -p "$out"
v="$build/apps/vorotet"
data="$here/data"
printf 'OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n' >"$out/cube.off"
"$v" offset "$data/l_bracket.off" --distance 2% -q -o "$out/lb+2.ply"
"$v" offset "$data/l_bracket.off" --distance -2% -q -o "$out/lb-2.ply"
"$v" offset "$data/cgal/fandisk.off" --distance 1% -q -o "$out/fandisk+1.ply"
"$v" voronoi "$data/l_bracket.off" --filter medial -q -o "$out/lb_medial.ply" \
  --edges "$out/lb_medial_edges.ply"
if [[ -x "$build/apps/bench_voronoi" ]]; then
  "$build/apps/bench_voronoi" --write-inputs "$out/inputs" >/dev/null 2>&1
  "$v" voronoi "$out/inputs/bracket.off" --filter medial -q -o "$out/bracket_medial.ply" \
    --edges "$out/bracket_medial_edges.ply"
fi
"$v" distance "$data/cgal/fandisk.off" --resolution 64 -q -o "$out/fandisk64.nrrd"
"$v" distance "$data/cgal/fandisk.off" --resolution 64 --signed -q -o "$out/fandisk64s.nrrd"
"$v" convex-medial "$out/cube.off" -q -o "$out/cube_ma.ply" --seams "$out/cube_seams.ply"
cd "$out" && sha256sum ./*.ply ./*.nrrd | sed 's| \./| |'
