#!/usr/bin/env bash
# README command 1: set up a fresh Debian 12 machine, build in Release, and run the main job on
# the bundled default part (data/l_bracket.off). Outputs go to out/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
bash scripts/build.sh build -DVOROTET_BUILD_TESTS=OFF -DVOROTET_BUILD_BENCH=OFF
mkdir -p out
part=data/l_bracket.off
./build/apps/vorotet info "$part" --stats out/info.json
./build/apps/vorotet nearest "$part" --points data/l_bracket_points.txt -o out/nearest.csv \
  --stats out/nearest.json
echo
echo "outputs:"
echo "  $here/out/info.json     (vorotet info: counts, bbox, defects)"
echo "  $here/out/nearest.csv   (vorotet nearest: exact nearest feature per query point)"
echo "  $here/out/nearest.json  (timings)"
