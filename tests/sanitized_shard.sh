#!/usr/bin/env bash
# Runs one shard of the sanitized unit tests: COMMAND... (the test executable and its arguments).
# LeakSanitizer's own stop-the-world tracer sometimes crashes at process exit ("Tracer caught
# signal 11" ... "LeakSanitizer has encountered a fatal error") after every test has passed: an
# intermittent fault of the sanitizer runtime (seen once in CI on shard 1; two reruns of that
# shard passed), not a leak report. Then, and only then, the shard runs once more and the second
# run's result stands; a failed test, a leak report or any other error fails at once.
set -uo pipefail
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for attempt in 1 2; do
  "$@" >"$log" 2>&1
  rc=$?
  cat "$log"
  [ "$rc" -eq 0 ] && exit 0
  if [ "$attempt" -eq 1 ] &&
     grep -q "LeakSanitizer has encountered a fatal error" "$log" &&
     grep -q '^\[  PASSED  \]' "$log" &&
     ! grep -q '^\[  FAILED  \]' "$log" &&
     ! grep -q "ERROR: LeakSanitizer: detected memory leaks" "$log" &&
     ! grep -q "ERROR: AddressSanitizer" "$log" &&
     ! grep -q "runtime error:" "$log"; then
    echo "sanitized_shard.sh: every test passed, but LeakSanitizer's tracer crashed at exit (rc $rc): running the shard once more" >&2
    continue
  fi
  exit "$rc"
done
