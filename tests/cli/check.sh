# Shared by the CLI option tests: check CODE NEEDLE ARGS... runs `$program ARGS` and fails the
# test (fail=1) unless it exits CODE with one stderr line holding NEEDLE and leaves $out empty.
# The caller sets program, out (an empty directory), fail and count.
check() {
  local want="$1" needle="$2"
  shift 2
  count=$((count + 1))
  local err code lines left
  err="$("$program" "$@" 2>&1 >/dev/null)"
  code=$?
  lines=$(printf '%s\n' "$err" | grep -c .)
  left="$(ls -A "$out")"
  if [[ $code -ne $want || $lines -ne 1 || "$err" != *"$needle"* || -n "$left" ]]; then
    echo "FAIL: $(basename "$program") $*: exit $code (want $want, message with '$needle')," \
      "stderr: $err, left: ${left:-nothing}"
    fail=1
  fi
  rm -rf "$out"
  mkdir "$out"
}
