#!/usr/bin/env bash
# A run stopped by a terminating signal leaves no file behind: `timeout` sends SIGTERM to a
# `distance` job (two outputs, -o and --stats, so two temporaries open) half a second after it
# starts; the job must die by the signal (timeout's exit 124) and leave its output directory
# empty. A trial of the corpus run (scripts/corpus.sh, 20 s limit) found the temporaries of its
# two timed-out offsets left behind (`.vorotet.PID.0.offset.ply`). SIGINT and SIGHUP take the
# same handler; they are not sent here, since a shell that starts a job in the background makes
# it ignore SIGINT, and the program then keeps it ignored.
# Usage: interrupted.sh VOROTET DATA_DIR
set -u
vorotet="$1"
data="$2"
tmp="$(mktemp -d)"
fail=0
mkdir "$tmp/out"
# 64 million samples of the cube's distance, one thread: 3.9 s (Release, on a shared 2-core
# machine), 250 MB. The temporaries are made before the input is read, so they exist at 0.5 s.
timeout -s TERM -k 10 0.5 "$vorotet" distance "$data/good/cube.off" --resolution 400 --threads 1 \
  -q -o "$tmp/out/d.nrrd" --stats "$tmp/out/d.json" 2>"$tmp/err"
code=$?
left="$(ls -A "$tmp/out")"
if [[ $code -ne 124 ]]; then
  echo "FAIL: the job was to be stopped by SIGTERM (timeout's exit 124), got exit $code:" \
    "$(cat "$tmp/err")"
  fail=1
fi
if [[ -n "$left" ]]; then
  echo "FAIL: a job stopped by SIGTERM left: $left"
  fail=1
fi
rm -rf "$tmp"
[[ $fail -eq 0 ]] && echo "interrupted: SIGTERM left no file"
exit $fail
