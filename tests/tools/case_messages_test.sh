#!/usr/bin/env bash
# The command line's handling of a case: an out-of-range value is refused (exit 2) with
# the exact message, ending at the range or its unit; a case file without [[stage]]
# runs the paper's three stages with the values of examples/paper.toml.
# Usage: case_messages_test.sh CRUMBLE SOURCE_DIR
set -uo pipefail
CRUMBLE="$1" SRC="$2"
fail() { echo "case_messages_test: FAIL: $*" >&2; exit 1; }
TMP="$(mktemp -d "${TMPDIR:-/tmp}/crumble_case.XXXXXX")" || fail "mktemp"
[ -n "${KEEP_TMP:-}" ] && echo "case_messages_test: keeping $TMP" || trap 'rm -rf "$TMP"' EXIT
export OMP_NUM_THREADS=1

refused() {  # refused MESSAGE ARGS...: exit 2 and exactly "error: MESSAGE" on stderr
  local msg=$1; shift
  "$CRUMBLE" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "crumble $* exited $rc, not 2"
  [ "$(cat "$TMP/err")" = "error: $msg" ] || fail "crumble $*: '$(cat "$TMP/err")', expected 'error: $msg'"
}
refused "--set sample.nx: 'sample.nx' = -3 is out of range [0, 1000000]" \
  run "$SRC/examples/quick.toml" --out "$TMP/r1" --set sample.nx=-3
refused "--set contact.chi: 'contact.chi' = 80 is out of range [0, 50] %" \
  run "$SRC/examples/quick.toml" --out "$TMP/r1" --set contact.chi=80
refused "--set stage.relax.gamma0: 'stage.relax.gamma0' = -1 is out of range (0, 10]" \
  run "$SRC/examples/quick.toml" --out "$TMP/r1" --set stage.relax.gamma0=-1
printf '[sample]\nnx = -3\nny = 8\n' >"$TMP/bad.toml"
refused "$TMP/bad.toml:2: 'sample.nx' = -3 is out of range [0, 1000000]" run "$TMP/bad.toml" --out "$TMP/r1"
[ ! -e "$TMP/r1" ] || fail "a refused case made its run directory"
# --out naming a file: refused (exit 2), not a crash.
: >"$TMP/afile"
"$CRUMBLE" run "$SRC/examples/quick.toml" --out "$TMP/afile" >"$TMP/out" 2>"$TMP/err"
rc=$?
[ "$rc" -eq 2 ] || fail "--out FILE exited $rc, not 2: $(cat "$TMP/err")"
grep -q "^error: cannot make the run directory '$TMP/afile': " "$TMP/err" || fail "--out FILE: '$(cat "$TMP/err")'"

# No [[stage]]: compress, relax, fracture with the paper's values.
printf '[sample]\nnx = 12\nny = 12\nseed = 3\n[output]\ntimeseries_every = 100\n' >"$TMP/nostage.toml"
"$CRUMBLE" run "$TMP/nostage.toml" --out "$TMP/r2" --threads 1 --set stage.relax.cycles=0.25 \
    --set stage.fracture.max_strain=0.1 >"$TMP/run.out" 2>&1 || { cat "$TMP/run.out"; fail "a case without [[stage]] did not run"; }
/usr/bin/python3 - "$TMP/r2" "$SRC/examples/paper.toml" <<'PYEOF' || fail "the default stages"
import json, sys, tomllib
run, paper = sys.argv[1:]
resolved = tomllib.load(open(f"{run}/config.toml", "rb"))["stage"]
given = tomllib.load(open(paper, "rb"))["stage"]
assert [s["type"] for s in resolved] == ["compress", "relax", "fracture"], resolved
for r, g in zip(resolved, given):  # every value paper.toml gives, but the two changed with --set
    for k, v in g.items():
        if (r["type"], k) not in {("relax", "cycles")}:
            assert r[k] == v, (r["type"], k, r[k], v)
assert resolved[1]["cycles"] == 0.25 and resolved[2]["max_strain"] == 0.1
s = json.load(open(f"{run}/summary.json"))
assert [st["type"] for st in s["stages"]] == ["compress", "relax", "fracture"], s["stages"]
assert all(st["steps"] > 0 for st in s["stages"]) and s["particles"] == 144
PYEOF
echo "case_messages_test: OK"
