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
ls -A "$tmp" | grep -q tmp && { echo "FAIL: temporary file left behind"; fail=1; }
rm -rf "$tmp"
exit $fail
