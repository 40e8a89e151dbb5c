#!/usr/bin/env bash
# Every file in tests/data/bad/ must make `vorotet info` exit 2 with one stderr line naming the
# file, and never crash (exit codes >= 128 are signals). Also checks usage errors and that a
# failing `nearest` leaves no output file behind.
set -u
vorotet="$1"
data="$2"
fail=0
count=0
for f in "$data"/bad/*; do
  count=$((count + 1))
  err="$("$vorotet" info "$f" 2>&1 >/dev/null)"
  code=$?
  lines=$(printf '%s\n' "$err" | grep -c .)
  if [[ $code -ne 2 || "$err" != *"$f"* || $lines -ne 1 ]]; then
    echo "FAIL: $f: exit $code, stderr: $err"
    fail=1
  fi
done
echo "$count bad files checked"
[[ $count -ge 10 ]] || { echo "FAIL: expected at least 10 bad files"; fail=1; }
# Usage error.
"$vorotet" info >/dev/null 2>&1; [[ $? -eq 2 ]] || { echo "FAIL: usage error must exit 2"; fail=1; }
# Bad points file: exit 2, message names file and line, no output left.
tmp="$(mktemp -d)"
printf '0 0 0\n1 2\n' >"$tmp/pts.txt"
err="$("$vorotet" nearest "$data/good/cube.off" --points "$tmp/pts.txt" -o "$tmp/out.csv" 2>&1)"
code=$?
if [[ $code -ne 2 || "$err" != *"pts.txt:2"* || -e "$tmp/out.csv" ]]; then
  echo "FAIL: bad points file: exit $code, stderr: $err"
  fail=1
fi
# vorotet voronoi: bad options exit 2 before any work and leave no output.
cube="$data/good/cube.off"
for args in "--filter bogus" "--resolution 0" "--resolution abc" "--max-depth 61" \
            "--max-depth -1" "--margin -1" "--domain 1 2 3 0 0 0" "--tolerance 0" \
            "--tolerance -1e-3" "--tolerance nan"; do
  # shellcheck disable=SC2086
  err="$("$vorotet" voronoi "$cube" $args -o "$tmp/v.ply" 2>&1)"
  code=$?
  if [[ $code -ne 2 || -e "$tmp/v.ply" || -z "$err" ]]; then
    echo "FAIL: voronoi $args: exit $code, stderr: $err"
    fail=1
  fi
done
"$vorotet" voronoi "$cube" >/dev/null 2>&1; [[ $? -eq 2 ]] || { echo "FAIL: voronoi without -o must exit 2"; fail=1; }
bad_file="$(ls "$data"/bad/* | head -1)"
err="$("$vorotet" voronoi "$bad_file" -o "$tmp/v.ply" 2>&1)"
code=$?
[[ $code -eq 2 && "$err" == *"$bad_file"* && ! -e "$tmp/v.ply" ]] || { echo "FAIL: voronoi bad file: exit $code, stderr: $err"; fail=1; }
"$vorotet" voronoi "$cube" --resolution 2 --max-depth 3 -o "$tmp/v.ply" --edges /nonexistent/dir/e.ply >/dev/null 2>&1
code=$?
[[ $code -ne 0 && ! -e "$tmp/v.ply" ]] || { echo "FAIL: voronoi unwritable --edges: exit $code, sheets left: $(ls "$tmp")"; fail=1; }
if ! "$vorotet" voronoi "$cube" --resolution 2 --max-depth 3 -o "$tmp/v.ply" --edges "$tmp/e.ply" \
       --stats "$tmp/s.json" --quiet || ! grep -q '"triangles"' "$tmp/s.json" || [[ ! -s "$tmp/e.ply" ]]; then
  echo "FAIL: voronoi good run"
  fail=1
fi
# vorotet offset / shell: bad options and inputs exit 2 and leave no output.
for args in "--distance 0" "--distance abc" "--distance 2%%" "--distance 0.1 --tolerance 0" \
            "--distance 0.1 --resolution 0" "--distance 0.1 --max-depth 61" \
            "--distance 0.1 --threads -1"; do
  # shellcheck disable=SC2086
  err="$("$vorotet" offset "$cube" $args -o "$tmp/o.ply" 2>&1)"
  code=$?
  if [[ $code -ne 2 || -e "$tmp/o.ply" || -z "$err" ]]; then
    echo "FAIL: offset $args: exit $code, stderr: $err"
    fail=1
  fi
done
err="$("$vorotet" offset "$cube" --distance 0.1 -o "$tmp/o.xyz" 2>&1)"
[[ $? -eq 2 && ! -e "$tmp/o.xyz" ]] || { echo "FAIL: offset unknown format: $err"; fail=1; }
err="$("$vorotet" offset "$bad_file" --distance 0.1 -o "$tmp/o.ply" 2>&1)"
code=$?
[[ $code -eq 2 && "$err" == *"$bad_file"* && ! -e "$tmp/o.ply" ]] || { echo "FAIL: offset bad file: exit $code, stderr: $err"; fail=1; }
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >"$tmp/open.off"
err="$("$vorotet" offset "$tmp/open.off" --distance=-0.1 -o "$tmp/o.ply" 2>&1)"
code=$?
[[ $code -eq 2 && "$err" == *"open.off"* && ! -e "$tmp/o.ply" ]] || { echo "FAIL: inward offset of an open surface: exit $code, stderr: $err"; fail=1; }
err="$("$vorotet" shell "$tmp/open.off" --thickness 0.1 -o "$tmp/o.ply" 2>&1)"
[[ $? -eq 2 && ! -e "$tmp/o.ply" ]] || { echo "FAIL: shell of an open surface: $err"; fail=1; }
err="$("$vorotet" shell "$cube" --thickness=-0.1 -o "$tmp/o.ply" 2>&1)"
[[ $? -eq 2 && ! -e "$tmp/o.ply" ]] || { echo "FAIL: shell with negative thickness: $err"; fail=1; }
# An output that cannot be written exits 3 (the user's, not an internal error), before any work.
for sub in "offset $cube --distance 0.1" "voronoi $cube --resolution 2 --max-depth 3" \
           "distance $cube --resolution 8" "convex-medial $cube"; do
  # shellcheck disable=SC2086
  "$vorotet" $sub -o /nonexistent/dir/o.ply >/dev/null 2>&1
  code=$?
  [[ $code -eq 3 ]] || { echo "FAIL: $sub into a missing directory: exit $code"; fail=1; }
done
# convex-medial: a --seams that cannot be written leaves no sheets file either.
"$vorotet" convex-medial "$cube" -o "$tmp/cm.ply" --seams /nonexistent/dir/s.ply >/dev/null 2>&1
code=$?
[[ $code -eq 3 && ! -e "$tmp/cm.ply" ]] || { echo "FAIL: convex-medial unwritable --seams: exit $code"; fail=1; }
"$vorotet" convex-medial "$cube" -o "$tmp/cm.ply" --seams "$tmp/cm.ply" >/dev/null 2>&1
[[ $? -eq 2 && ! -e "$tmp/cm.ply" ]] || { echo "FAIL: convex-medial --seams equal to -o"; fail=1; }
# distance: a negative --threads is a usage error.
"$vorotet" distance "$cube" --resolution 8 --threads -1 -o "$tmp/d.nrrd" >/dev/null 2>&1
code=$?
[[ $code -eq 2 && ! -e "$tmp/d.nrrd" ]] || { echo "FAIL: distance --threads -1: exit $code"; fail=1; }
if ! "$vorotet" offset "$cube" --distance=-5% -o "$tmp/o.off" --stats "$tmp/o.json" --quiet ||
   ! grep -q '"triangles"' "$tmp/o.json" || [[ ! -s "$tmp/o.off" ]]; then
  echo "FAIL: offset good run"
  fail=1
fi
if ! "$vorotet" shell "$cube" --thickness 5% -o "$tmp/s.stl" --quiet || [[ ! -s "$tmp/s.stl" ]]; then
  echo "FAIL: shell good run"
  fail=1
fi
ls -A "$tmp" | grep -q tmp && { echo "FAIL: temporary file left behind"; fail=1; }
rm -rf "$tmp"
exit $fail
