#!/usr/bin/env bash
# README command 2: set up a fresh Debian 12 machine, build in Release and run every test that
# CI runs: the unit, regression and release (heavier real-mesh) suites, the exported-package
# check, and the unit, regression (with the CLI) and release suites under ASan+UBSan. `slow` tests
# are run by hand:
# ctest --test-dir build -L slow.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
start=$(date +%s)

echo "== Release build and tests"
bash scripts/build.sh build -DVOROTET_BUILD_TESTS=ON -DVOROTET_BUILD_BENCH=ON
ctest --test-dir build -L 'unit|regression|release' --output-on-failure -j"$(nproc)" --timeout 900

echo "== Exported package: install, then find_package(vorotet) from a consumer project"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install build --prefix "$prefix/install" >/dev/null
cmake -S tests/install -B "$prefix/consumer" -DCMAKE_PREFIX_PATH="$prefix/install" \
  -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$prefix/consumer" -j"$(nproc)" >/dev/null
"$prefix/consumer/consumer" data/l_bracket.off
# The Python module, imported from the prefix alone (docs/python.md).
(cd "$prefix" && PYTHONPATH="$prefix/install/lib/python3/dist-packages" /usr/bin/python3 -c \
  "import vorotet; V, F, name = vorotet.load('$here/data/l_bracket.off')[0]
print('python: vorotet', vorotet.__version__, name, vorotet.info(V, F)['triangles'], 'triangles')")

echo "== ASan+UBSan build and tests"
# -g1 (line tables only: file and line in every report) builds the CGAL-heavy translation units
# 17% faster than -g (solid_union.cpp: 229 -> 190 s here); the code is the same -O2 code.
# The vorotet program too, so the CLI tests (unit) run under the sanitizers, and the release
# suite (offsets of real meshes): about 6 minutes more (build 1.4, CLI 0.8, release 3.9).
bash scripts/build.sh build-asan -DVOROTET_SANITIZE=ON -DVOROTET_BUILD_TESTS=ON -DVOROTET_BUILD_BENCH=OFF -DVOROTET_BUILD_APPS=ON -DVOROTET_BUILD_PYTHON=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan -L 'unit|regression|release' --output-on-failure -j"$(nproc)" \
  --timeout 1800

echo "== all tests passed in $(( $(date +%s) - start )) s"
