#!/usr/bin/env bash
# Every subcommand checks every option before it reads its input or does any work, and writes its
# outputs all or none. Each bad option below must exit with its code (2 usage, 3 an output that
# cannot be written) and one stderr line naming the option as typed, and leave no file behind
# (no output, no temporary). Option errors are given with an input that does not exist: the
# option's message (not "no such file") shows that the option was checked first.
# Usage: options.sh VOROTET DATA_DIR
set -u
vorotet="$1"
data="$2"
cube="$data/good/cube.off"
missing="/nonexistent/input.off"
tmp="$(mktemp -d)"
out="$tmp/out"
mkdir "$out"
fail=0
count=0

program="$vorotet"
# shellcheck source=check.sh
source "$(dirname "${BASH_SOURCE[0]}")/check.sh"

# Usage errors: exit 2 before the input is read.
check 2 "--weld-tolerance" info "$missing" --weld-tolerance -1
check 2 "--weld-tolerance" info "$missing" --weld-tolerance 0.5
check 2 "--bogus" info "$cube" --bogus
check 2 "--grid" nearest "$missing" --points p.txt --grid maybe -o "$out/n.csv"
check 2 "--points" nearest "$cube" -o "$out/n.csv"
check 2 "--weld-tolerance" nearest "$missing" --points p.txt --weld-tolerance nan -o "$out/n.csv"
check 2 "--resolution" distance "$missing" -o "$out/d.nrrd"
check 2 "--resolution" distance "$missing" --resolution 8 --spacing 0.1 -o "$out/d.nrrd"
check 2 "--resolution" distance "$missing" --resolution 1 -o "$out/d.nrrd"
check 2 "--resolution" distance "$missing" --resolution -3 -o "$out/d.nrrd"
check 2 "--resolution" distance "$missing" --resolution abc -o "$out/d.nrrd"
check 2 "--spacing" distance "$missing" --spacing -1 -o "$out/d.nrrd"
check 2 "--spacing" distance "$missing" --spacing inf -o "$out/d.nrrd"
check 2 "--margin" distance "$missing" --resolution 8 --margin -1 -o "$out/d.nrrd"
check 2 "--margin" distance "$missing" --resolution 8 --margin nan -o "$out/d.nrrd"
check 2 "--band" distance "$missing" --resolution 8 --band -1 -o "$out/d.nrrd"
check 2 "--band" distance "$missing" --resolution 8 --band inf -o "$out/d.nrrd"
check 2 "--threads" distance "$missing" --resolution 8 --threads -1 -o "$out/d.nrrd"
check 2 "--threads" distance "$missing" --resolution 8 --threads 100000 -o "$out/d.nrrd"
check 2 "--output" distance "$cube" --resolution 8
check 2 "--output" convex-medial "$cube"
check 2 "--seams" convex-medial "$missing" -o "$out/c.ply" --seams "$out/c.ply"
check 2 "--seams" convex-medial "$missing" -o "$out/c.ply" --seams "$out/./c.ply"
check 2 "--stats" convex-medial "$missing" -o "$out/c.ply" --stats "$out/c.ply"
check 2 "--filter" voronoi "$missing" --filter bogus -o "$out/v.ply"
check 2 "--resolution" voronoi "$missing" --resolution 0 -o "$out/v.ply"
check 2 "--max-depth" voronoi "$missing" --max-depth 61 -o "$out/v.ply"
check 2 "--margin" voronoi "$missing" --margin -1 -o "$out/v.ply"
check 2 "--domain" voronoi "$missing" --domain 1 2 3 0 0 0 -o "$out/v.ply"
check 2 "--domain" voronoi "$missing" --domain 0 0 0 1 1 -o "$out/v.ply"
check 2 "--domain" voronoi "$missing" --domain -1e308 0 0 1e308 1 1 -o "$out/v.ply"
check 2 "--tolerance" voronoi "$missing" --tolerance 0 -o "$out/v.ply"
check 2 "--threads" voronoi "$missing" --threads -1 -o "$out/v.ply"
check 2 "--threads" voronoi "$missing" --threads 100000 -o "$out/v.ply"
check 2 "--edges" voronoi "$missing" -o "$out/v.ply" --edges "$out/v.ply"
check 2 "--stats" voronoi "$missing" -o "$out/v.ply" --edges "$out/e.ply" --stats "$out/e.ply"
check 2 "--distance" offset "$missing" --distance 0 -o "$out/o.ply"
check 2 "--distance" offset "$missing" --distance 0% -o "$out/o.ply"
check 2 "--distance" offset "$missing" --distance 2%% -o "$out/o.ply"
check 2 "--distance" offset "$missing" --distance nan -o "$out/o.ply"
check 2 "--distance" offset "$cube" -o "$out/o.ply"
check 2 "--tolerance" offset "$missing" --distance 1 --tolerance -1 -o "$out/o.ply"
check 2 "--resolution" offset "$missing" --distance 1 --resolution 0 -o "$out/o.ply"
check 2 "--max-depth" offset "$missing" --distance 1 --max-depth -1 -o "$out/o.ply"
check 2 "--threads" offset "$missing" --distance 1 --threads -1 -o "$out/o.ply"
check 2 "--threads" offset "$missing" --distance 1 --threads 70000 -o "$out/o.ply"
check 2 "--simplify-share" offset "$missing" --distance 1 --simplify-share 2 -o "$out/o.ply"
check 2 "unknown mesh format" offset "$missing" --distance 1 -o "$out/o.xyz"
check 2 "--stats" offset "$missing" --distance 1 -o "$out/o.ply" --stats "$out/o.ply"
check 2 "--thickness" shell "$missing" --thickness 0 -o "$out/o.ply"
check 2 "--thickness" shell "$missing" --thickness=-1 -o "$out/o.ply"
check 2 "--thickness" shell "$missing" --thickness=-2% -o "$out/o.ply"
check 2 "--resolution" shell "$missing" --thickness 1 --resolution 0 -o "$out/o.ply"
check 2 "--threads" shell "$missing" --thickness 1 --threads -1 -o "$out/o.ply"

# Outputs that cannot be written: exit 3 before any work, nothing left (the primary neither
# when a secondary output is the one that cannot be written).
mkdir "$tmp/dir.ply" "$tmp/d.sites.nrrd"
printf 'x\n' >"$tmp/file"
for bad in "/nonexistent/dir/o.ply" "$tmp/file/o.ply" "$tmp/dir.ply"; do
  check 3 "$bad" offset "$cube" --distance 1 -o "$bad"
  check 3 "$bad" voronoi "$cube" -o "$out/v.ply" --edges "$bad"
  check 3 "$bad" convex-medial "$cube" -o "$out/c.ply" --seams "$bad"
  check 3 "$bad" nearest "$cube" --points p.txt -o "$out/n.csv" --stats "$bad"
  check 3 "$bad" info "$cube" --stats "$bad"
done
check 3 "--output" distance "$cube" --resolution 8 -o /nonexistent/dir/d.nrrd
# --closest-site writes OUT.sites.nrrd beside OUT.nrrd: here a directory.
check 3 "--closest-site" distance "$cube" --resolution 8 --closest-site -o "$tmp/d.nrrd"
[[ -e "$tmp/d.nrrd" ]] && { echo "FAIL: distance left its primary output"; fail=1; }
if [[ $(id -u) -ne 0 ]]; then  # root writes anywhere
  mkdir "$tmp/ro" && chmod a-w "$tmp/ro"
  check 3 "Permission denied" offset "$cube" --distance 1 -o "$tmp/ro/o.ply"
  check 3 "Permission denied" voronoi "$cube" -o "$out/v.ply" --edges "$tmp/ro/e.ply"
  chmod u+w "$tmp/ro"
fi

# A write that fails after the work (here: past the file size limit of 2 KiB, as on a full disk)
# exits 3 and leaves nothing. The outputs before it were written, which the message shows: it
# names the last one, the stats, larger than the limit (they repeat an input or output path of
# 2.2 KB), while the others are smaller. SIGXFSZ is ignored, so the write fails with EFBIG
# instead of killing the program. The offset (outward: rounded, so not a few flat faces) is
# larger than the limit itself.
printf '0 0 0\n0.25 0.5 0.125\n' >"$tmp/p.txt"
dots="$(printf './%.0s' $(seq 1100))"
long="$data/good/${dots}cube.off"
check_limited() {
  local needle="$1"
  shift
  count=$((count + 1))
  local err code
  err="$( (trap '' XFSZ; ulimit -f 2; "$vorotet" "$@" --quiet) 2>&1 >/dev/null)"
  code=$?
  if [[ $code -ne 3 || -n "$(ls -A "$out")" || "$err" != *"$needle: write failed"* ]]; then
    echo "FAIL: vorotet $* (2 KiB file size limit): exit $code (want 3, '$needle: write" \
      "failed'), stderr: $err, left: $(ls -A "$out")"
    fail=1
  fi
  rm -rf "$out"
  mkdir "$out"
}
check_limited "o.off" offset "$cube" --distance=5% -o "$out/o.off"
check_limited "v.json" voronoi "$long" --filter objects -o "$out/v.ply" --edges "$out/e.ply" \
  --stats "$out/v.json"
check_limited "c.json" convex-medial "$long" -o "$out/c.ply" --seams "$out/s.ply" \
  --stats "$out/c.json"
check_limited "n.json" nearest "$cube" --points "$tmp/p.txt" -o "$out/${dots}n.csv" \
  --stats "$out/n.json"

# Budgets: a grid (or field) estimated past --max-memory (default: half the memory) is refused
# before it is allocated, with exit 2, at once.
check 2 "--max-memory" offset "$missing" --distance 1 --max-memory 0 -o "$out/o.ply"
check 2 "--max-memory" voronoi "$missing" --max-memory abc -o "$out/v.ply"
check 2 "--max-memory" distance "$missing" --resolution 8 --max-memory=-1 -o "$out/d.nrrd"
start=$(date +%s%N)
check 2 "lower --resolution or raise --max-memory" offset "$cube" --distance 2% \
  --resolution 100000 -o "$out/o.ply"
ms=$((($(date +%s%N) - start) / 1000000))
[[ $ms -lt 2000 ]] || { echo "FAIL: offset --resolution 100000 took $ms ms to refuse"; fail=1; }
check 2 "raise --max-memory" shell "$cube" --thickness 2% --resolution 1000 -o "$out/o.ply"
# Far outward the offset is nearly a sphere the tolerance (relative to the part) must resolve:
# refused at once from that estimate, not when the refinement reaches the budget (it ran on).
start=$(date +%s%N)
check 2 "lower the distance" offset "$cube" --distance 1e300 -o "$out/o.ply"
check 2 "lower the distance" offset "$cube" --distance 1e5 --max-memory 1 -o "$out/o.ply"
ms=$((($(date +%s%N) - start) / 1000000))
[[ $ms -lt 2000 ]] || { echo "FAIL: offset --distance 1e300 took $ms ms to refuse"; fail=1; }
check 2 "raise --max-memory" voronoi "$cube" --resolution 64 --max-memory 0.01 -o "$out/v.ply"
check 2 "lower --resolution or --max-depth" voronoi "$cube" --uniform --max-depth 40 \
  -o "$out/v.ply"
check 2 "raise --max-memory" distance "$cube" --resolution 100000 -o "$out/d.nrrd"
check 2 "raise --spacing" distance "$cube" --spacing 1e-5 -o "$out/d.nrrd"
# Refinement stops at the budget with an error (the roots fit in 2 MiB, the refined grid not).
check 2 "the refinement would take the grid past" offset "$cube" --distance 2% --max-memory 0.002 \
  -o "$out/o.ply"
check 2 "the refinement would take the grid past" voronoi "$cube" --filter non-incident \
  --resolution 4 --max-depth 30 --max-memory 0.002 -o "$out/v.ply"
# A --max-depth the lattice cannot hold is lowered, said so, and the stats give the value used.
err="$("$vorotet" offset "$cube" --distance 2% --resolution 2 --max-depth 60 -o "$out/o.ply" \
       --stats "$out/o.json" 2>&1 >/dev/null)"
if [[ $? -ne 0 || "$err" != *"--max-depth 60 lowered to 57"* ]] ||
   ! grep -q '"max_depth": 57,' "$out/o.json" || ! grep -q '"max_depth_asked": 60,' "$out/o.json"; then
  echo "FAIL: offset --max-depth 60 at --resolution 2: stderr: $err, stats: $(cat "$out/o.json")"
  fail=1
fi
"$vorotet" offset "$cube" --distance 2% --resolution 2 --max-depth 60 -o "$out/o.ply" --quiet \
  2>"$tmp/err" && [[ ! -s "$tmp/err" ]] || { echo "FAIL: --quiet still notes the depth"; fail=1; }
rm -rf "$out"
mkdir "$out"

# Good runs write every output and no temporary.
if ! "$vorotet" distance "$cube" --resolution 8 --closest-site -o "$out/d.nrrd" \
     --stats "$out/d.json" --quiet || [[ ! -s "$out/d.nrrd" || ! -s "$out/d.sites.nrrd" ||
                                        ! -s "$out/d.json" ]]; then
  echo "FAIL: distance good run: $(ls -A "$out")"
  fail=1
fi
if ! "$vorotet" convex-medial "$cube" -o "$out/c.ply" --seams "$out/s.ply" \
     --stats "$out/c.json" --quiet || [[ ! -s "$out/c.ply" || ! -s "$out/s.ply" ||
                                        ! -s "$out/c.json" ]]; then
  echo "FAIL: convex-medial good run: $(ls -A "$out")"
  fail=1
fi
if ! "$vorotet" nearest "$cube" --points "$tmp/p.txt" -o "$out/n.csv" --quiet ||
   [[ $(grep -c . "$out/n.csv") -ne 3 ]]; then
  echo "FAIL: nearest good run"
  fail=1
fi
# An interrupted run (kill, Ctrl-C, hang-up) dies of its signal and leaves no output and no
# temporary: they exist from the option checks on, so the kill comes while it works.
rm -rf "$out"
mkdir "$out"
"$vorotet" voronoi "$cube" --filter all --resolution 8 -o "$out/v.ply" --stats "$out/v.json" \
  --quiet &
pid=$!
for _ in $(seq 100); do
  [[ $(find "$out" -name '.vorotet.*' | grep -c .) -eq 2 ]] && break
  sleep 0.05
done
kill -TERM "$pid"
wait "$pid"
code=$?
if [[ $code -ne 143 || -n "$(ls -A "$out")" ]]; then
  echo "FAIL: voronoi killed while working: exit $code (want 143), left: $(ls -A "$out")"
  fail=1
fi
rm -rf "$out"
mkdir "$out"
find "$tmp" -name '.vorotet.*' | grep -q . && { echo "FAIL: temporary file left behind"; fail=1; }
echo "$count bad uses checked"
rm -rf "$tmp"
exit $fail
