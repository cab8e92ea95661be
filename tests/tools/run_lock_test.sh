#!/usr/bin/env bash
# One writer per run directory, with real processes: while a run writes DIR, a second
# `crumble run --resume DIR` and a `crumble run CASE --out DIR --force` are refused at
# once (exit 2) naming the holder's pid, and touch nothing (so is `crumble analyze`); after the holder is killed
# (SIGKILL: its lock file stays behind) a resume takes the directory over, and a second
# resume is refused naming the new holder.
# Usage: run_lock_test.sh CRUMBLE CASE.toml
set -uo pipefail
CRUMBLE="$1" CASE="$2"
fail() { echo "run_lock_test: FAIL: $*" >&2; kill -KILL "${A:-}" "${B:-}" 2>/dev/null; exit 1; }
TMP="$(mktemp -d "${TMPDIR:-/tmp}/crumble_lock.XXXXXX")" || fail "mktemp"
[ -n "${KEEP_TMP:-}" ] && echo "run_lock_test: keeping $TMP" || trap 'rm -rf "$TMP"' EXIT
D="$TMP/run"
export OMP_NUM_THREADS=1

wait_for() {  # wait_for SECONDS COMMAND...: until the command succeeds
  local limit=$(( $(date +%s) + $1 )); shift
  until "$@"; do [ "$(date +%s)" -lt "$limit" ] || return 1; sleep 0.1; done
}
holds() { [ "$(cat "$D/.lock" 2>/dev/null)" = "$1" ]; }
refused_by() {  # refused_by PID ARGS...: crumble ARGS exits 2 at once with the message naming PID
  local pid=$1; shift
  local t0 rc msg
  t0=$(date +%s%N)
  "$CRUMBLE" "$@" >"$TMP/out" 2>"$TMP/err"; rc=$?
  local took=$(( ($(date +%s%N) - t0) / 1000000 ))
  [ "$rc" -eq 2 ] || fail "crumble $* exited $rc, not 2: $(cat "$TMP/err")"
  msg="error: run directory '$D' is being written by another process (pid $pid, which holds $D/.lock); one writer per run directory: wait for it to end, or stop it (kill -TERM $pid) and continue with crumble run --resume $D"
  [ "$(cat "$TMP/err")" = "$msg" ] || fail "crumble $*: message '$(cat "$TMP/err")', expected '$msg'"
  [ "$took" -lt 5000 ] || fail "crumble $* took $took ms to refuse"
}

# The holder: the 48 x 48 case (minutes), a checkpoint every 500 steps.
"$CRUMBLE" run "$CASE" --out "$D" --threads 1 --set output.checkpoint_every=500 >"$TMP/a.out" 2>&1 &
A=$!
wait_for 120 test -f "$D/checkpoint.bin" || fail "no checkpoint from the first run: $(cat "$TMP/a.out")"
holds "$A" || fail "$D/.lock holds '$(cat "$D/.lock")', not the run's pid $A"
kill -0 "$A" 2>/dev/null || fail "the first run ended early: $(cat "$TMP/a.out")"

refused_by "$A" run --resume "$D"
refused_by "$A" run "$CASE" --out "$D" --force
refused_by "$A" run "$CASE" --out "$D"
refused_by "$A" analyze "$D"   # it rewrites summary.json: a writer too
[ -f "$D/config.toml" ] && [ -f "$D/checkpoint.bin" ] && [ -f "$D/log.txt" ] || fail "a refused writer removed the run's files"
[ "$(grep -c ') run ' "$D/log.txt")" -eq 1 ] || fail "log.txt: not one run started: $(grep ') run ' "$D/log.txt")"

# The holder dies without releasing anything by hand; the kernel drops its lock.
kill -KILL "$A"
wait "$A" 2>/dev/null
holds "$A" || fail "the dead run's lock file changed: '$(cat "$D/.lock")'"
"$CRUMBLE" run --resume "$D" --threads 1 >"$TMP/b.out" 2>&1 &
B=$!
wait_for 60 holds "$B" || fail "the resume did not take the stale lock: .lock '$(cat "$D/.lock")', $(cat "$TMP/b.out")"
wait_for 60 grep -q "resumed at step" "$D/log.txt" || fail "the resume did not start: $(cat "$TMP/b.out")"
refused_by "$B" run --resume "$D"

# The holder stopped cleanly: a checkpoint, exit 143.
kill -TERM "$B"
wait "$B"
rc=$?
[ "$rc" -eq 143 ] || fail "the resume stopped by SIGTERM exited $rc: $(cat "$TMP/b.out")"
grep -q "interrupted at step" "$D/log.txt" || fail "log.txt lacks the interruption"
echo "run_lock_test: OK"
