#!/usr/bin/env bash
# Unpacks data/meshes/*.off from Debian's libcgal-demo (data.tar.gz) into data/cgal/.
# Idempotent; the unpacked files are not committed (see .gitignore).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="$here/cgal"
tarball=/usr/share/doc/libcgal-dev/data.tar.gz
if [[ -f "$out/.done" ]]; then exit 0; fi
if [[ ! -f "$tarball" ]]; then
  echo "fetch_cgal_meshes: $tarball not found (install libcgal-demo)" >&2
  exit 1
fi
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
tar -xzf "$tarball" -C "$tmp" --wildcards '*meshes/*.off'
find "$tmp" -path '*meshes/*.off' -exec cp {} "$out/" \;
touch "$out/.done"
echo "fetch_cgal_meshes: $(ls "$out"/*.off | wc -l) meshes in $out" >&2
