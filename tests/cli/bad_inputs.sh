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
            "--max-depth -1" "--margin -1" "--domain 1 2 3 0 0 0"; do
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
ls -A "$tmp" | grep -q tmp && { echo "FAIL: temporary file left behind"; fail=1; }
rm -rf "$tmp"
exit $fail
