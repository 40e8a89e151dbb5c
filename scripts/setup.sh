#!/usr/bin/env bash
# Installs every Debian package Vorotet needs (idempotent: a no-op when all are present) and
# unpacks the CGAL demo meshes into data/cgal/ for tests and benchmarks.
# Usage: scripts/setup.sh [EXTRA_PACKAGE...]   (as root, or with sudo available)
# Extra packages are installed too (scripts/fuzz.sh asks for clang and libFuzzer's runtime this
# way, so the normal CI does not pay for them).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake ninja-build pkg-config
  libcgal-dev libcgal-demo libgmp-dev libmpfr-dev libboost-dev libboost-iostreams-dev
  libopenmesh-dev libtet1.5-dev libtbb-dev libeigen3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenvdb-dev libembree-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  "$@"
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "setup: all packages present" >&2
fi

# CGAL demo meshes (armadillo, fandisk, bunny00, ...), used by tests and benchmarks.
bash "$here/data/fetch_cgal_meshes.sh"
