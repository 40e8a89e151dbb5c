#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan, in build-fuzz/), their seed corpora, and runs
# each target for S seconds, one after the other; then prints per target: executions, coverage
# (cov, ft), corpus size, peak RSS and the crashes found. docs/RELIABILITY.md, "Fuzzing".
# Usage: scripts/fuzz.sh [TARGET...] [--seconds S]
#   TARGET: fuzz_read_off fuzz_read_obj fuzz_read_stl fuzz_read_ply fuzz_scene (default: all)
#   S: seconds per target (default 600)
# Environment: FUZZ_JOBS (build parallelism, default 2), FUZZ_BUILD (default build-fuzz).
# The corpus of each target grows in build-fuzz/corpus/TARGET across runs; findings (crash-*,
# leak-*, oom-*, timeout-*) land in build-fuzz/findings/TARGET/, logs in build-fuzz/logs/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
all_targets=(fuzz_read_off fuzz_read_obj fuzz_read_stl fuzz_read_ply fuzz_scene)
seconds=600
targets=()
while (($#)); do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --seconds=*) seconds="${1#*=}"; shift ;;
    -h|--help) sed -n '2,10p' "${BASH_SOURCE[0]}"; exit 0 ;;
    fuzz_*) targets+=("$1"); shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (targets: ${all_targets[*]})" >&2; exit 2 ;;
  esac
done
((${#targets[@]})) || targets=("${all_targets[@]}")
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: --seconds needs an integer" >&2; exit 2; }

# The project's packages and data/cgal, plus clang, libFuzzer's runtime and the symbolizer.
bash "$here/scripts/setup.sh" clang libclang-rt-14-dev llvm-14

commit="$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)"
git -C "$here" diff --quiet HEAD -- libvoronoi tests/fuzz 2>/dev/null || commit+="-dirty"
build="${FUZZ_BUILD:-$here/build-fuzz}"
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$here" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DVOROTET_BUILD_FUZZ=ON -DVOROTET_BUILD_TESTS=OFF \
    -DVOROTET_BUILD_BENCH=OFF -DVOROTET_BUILD_APPS=OFF -DVOROTET_BUILD_PYTHON=OFF >/dev/null
fi
cmake --build "$build" -j"${FUZZ_JOBS:-2}" --target "${targets[@]}"

python3 "$here/scripts/fuzz_seeds.py" "$build/seeds"
cat "$here"/tests/fuzz/{off,obj,stl,ply}.dict >"$build/scene.dict"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
summary=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" findings="$build/findings/$t" log="$build/logs/$t.log"
  mkdir -p "$corpus" "$findings" "$build/logs"
  case "$t" in
    fuzz_scene) dict="$build/scene.dict" ;;
    *) dict="$here/tests/fuzz/${t#fuzz_read_}.dict" ;;
  esac
  before=$(find "$findings" -type f | wc -l)
  echo "fuzz.sh: $t for $seconds s (log $log)" >&2
  # One process; inputs up to 64 KiB; a single allocation over 256 MB, 2 GB of RSS or 10 s on
  # one input is a finding. libFuzzer stops at the first finding.
  set +e
  "$build/tests/fuzz/$t" "$corpus" "$build/seeds/$t" -dict="$dict" -max_total_time="$seconds" \
    -max_len=65536 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=256 -print_final_stats=1 \
    -artifact_prefix="$findings/" >"$log" 2>&1
  code=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")
  found=$(($(find "$findings" -type f | wc -l) - before))
  status=ok
  if ((code != 0)); then
    status="FINDING (exit $code): $(grep -m1 -E 'ERROR: |property violated|SUMMARY: ' "$log" || true)"
  fi
  summary+=("$(printf '%-14s %6s s  execs %-10s cov %-6s ft %-6s corpus %-6s rss %-5s MB  findings %s  %s' \
    "$t" "$seconds" "${execs:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "${rss:-?}" "$found" "$status")")
  echo "${summary[-1]}" >&2
done
echo
echo "fuzz.sh summary (built from $commit, finished $(date -u +%FT%TZ)):"
printf '%s\n' "${summary[@]}"
grep -q FINDING <<<"${summary[*]}" && exit 1
exit 0
