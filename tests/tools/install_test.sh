#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then the installed files used from a
# directory outside the source and build trees: the command runs a tiny case and a
# tiny sweep (its figures drawn by the installed figures.py), the man page names the
# subcommands, and Debian's python3 imports the installed module with only
# PYTHONPATH=PREFIX/lib/python3/dist-packages and runs a case without stages.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR PYMODULE(ON|OFF)
set -uo pipefail
BUILD="$1" SRC="$2" PYMODULE="$3"
PY=/usr/bin/python3
fail() { echo "install_test: FAIL: $*" >&2; exit 1; }
command -v cmake >/dev/null || { echo "SKIPPED: cmake missing"; exit 77; }

TMP="$(mktemp -d "${TMPDIR:-/tmp}/crumble_install.XXXXXX")" || fail "mktemp"
[ -n "${KEEP_TMP:-}" ] && echo "install_test: keeping $TMP" || trap 'rm -rf "$TMP"' EXIT
P="$TMP/prefix"
cmake --install "$BUILD" --prefix "$P" >"$TMP/install.log" 2>&1 || { cat "$TMP/install.log"; fail "cmake --install"; }

# --- the files, where they belong --------------------------------------------
[ -x "$P/bin/crumble" ] || fail "no executable $P/bin/crumble"
for f in share/crumble/examples/quick.toml share/crumble/examples/paper.toml share/crumble/examples/pair/pair.csv \
         share/crumble/examples/sweep/reduced_base.toml share/crumble/examples/python/read_run.py \
         share/crumble/README.md share/crumble/ARCHITECTURE.md share/crumble/docs/reliability.md \
         share/crumble/docs/results/reduced_48x48/README.md share/crumble/tools/figures.py share/man/man1/crumble.1; do
  [ -f "$P/$f" ] || fail "not installed: $f"
done
other=$(find "$P/share/crumble/docs" -type f ! -name '*.md' | head -3)
[ -z "$other" ] || fail "docs hold more than Markdown: $other"
ndocs=$(find "$P/share/crumble/docs" -name '*.md' | wc -l)
nsrc=$(find "$SRC/docs" -name '*.md' | wc -l)
[ "$ndocs" -eq "$nsrc" ] || fail "$ndocs Markdown docs installed, $nsrc in docs/"
size=$(du -sk "$P/share/crumble" | cut -f1)
[ "$size" -lt 5000 ] || fail "share/crumble is $size kB (run data installed?)"

# --- the man page: help2man's, with every subcommand --------------------------
grep -q '^\.TH CRUMBLE "1"' "$P/share/man/man1/crumble.1" || fail "crumble.1 has no .TH CRUMBLE 1 header"
for sub in run sweep analyze boxcount movie params bench; do
  grep -q "^\.SS \"crumble $sub\"" "$P/share/man/man1/crumble.1" || fail "crumble.1 lacks the section of $sub"
done
grep -q -- '--resume' "$P/share/man/man1/crumble.1" || fail "crumble.1 lacks run's --resume"
if grep -q -- "$BUILD" "$P/share/man/man1/crumble.1"; then fail "crumble.1 names the build tree"; fi
if command -v man >/dev/null; then
  MANWIDTH=100 man -l "$P/share/man/man1/crumble.1" 2>/dev/null | grep -q "crumble - 2D DEM of adhesive powders" ||
    fail "man -l does not render the NAME line"
fi

# --- version: the project's and the commit, as the build wrote them -----------
pkgver=$(cat "$BUILD/version.txt")                # 0.1.0+g<commit>
commit=$(sed 's/^[^+]*+g//; s/\.dirty$/-dirty/' "$BUILD/version.txt")
project=${pkgver%%+*}
[[ "$commit" =~ ^([0-9a-f]{12}(-dirty)?|unknown)$ ]] || fail "version.txt '$pkgver': no commit"
got=$("$P/bin/crumble" --version) || fail "crumble --version failed"
[ "$got" = "crumble $project (commit $commit)" ] || fail "--version printed '$got', expected 'crumble $project (commit $commit)'"

# The sanitizers' options (the asan preset's suppressions) survive the clean environment.
san=()
for v in ASAN_OPTIONS LSAN_OPTIONS UBSAN_OPTIONS; do [ -n "${!v:-}" ] && san+=("$v=${!v}"); done

# --- a tiny case, run by the installed binary from outside the trees ----------
W="$TMP/work"
mkdir -p "$W"
cd "$W" || fail "cd $W"
case "$PWD" in "$SRC"*|"$BUILD"*) fail "work directory $PWD is inside the tree" ;; esac
tiny=(--set sample.nx=12 --set sample.ny=12 --set sample.delta=1.0 --set sample.seed=3
      --set stage.compress.check_every=500 --set stage.compress.settle=none --set stage.relax.cycles=0.25 --set stage.fracture.max_strain=0.15
      --set output.timeseries_every=100)
env -i PATH=/usr/bin:/bin HOME="$TMP" "${san[@]}" OMP_NUM_THREADS=1 "$P/bin/crumble" run "$P/share/crumble/examples/quick.toml" \
    "${tiny[@]}" --threads 1 >"$W/run.out" 2>&1 || { cat "$W/run.out"; fail "installed crumble run failed"; }
R="$W/runs/quick"   # the default run directory, relative to the working directory
[ -f "$R/summary.json" ] || fail "no $R/summary.json"
"$PY" - "$R/summary.json" "$project" "$commit" <<'PYEOF' || fail "summary.json"
import json, math, sys
s = json.load(open(sys.argv[1]))
assert s["crumble_version"] == sys.argv[2], s["crumble_version"]
assert s["crumble_commit"] == sys.argv[3], s["crumble_commit"]
assert s["particles"] == 144, s["particles"]
assert [st["type"] for st in s["stages"]] == ["compress", "relax", "fracture"], s["stages"]
assert all(st["steps"] > 0 for st in s["stages"]), s["stages"]
assert s["crack_powders"] > 0 and math.isfinite(s["free_area_fraction"]), (s["crack_powders"], s["free_area_fraction"])
PYEOF
grep -q "crumble $project (commit $commit) run" "$R/log.txt" || fail "log.txt does not name version and commit"
if grep -rIl -- "$SRC" "$R" >/dev/null; then fail "the run's files name the source tree: $(grep -rIl -- "$SRC" "$R")"; fi

# --- a tiny sweep: its tables, and its figures from the installed figures.py ----
cat >"$W/tiny.toml" <<'TOML'
[sample]
nx = 12
ny = 12
seed = 3
[[stage]]
type = "compress"
check_every = 500
settle = "none"   # the layout is tested here, not the protocol (the settle triples an ASan run)
[[stage]]
type = "relax"
cycles = 0.25
[[stage]]
type = "fracture"
max_strain = 0.15
TOML
cat >"$W/sweep.toml" <<'TOML'
base = "tiny.toml"
out = "sw"
chi = [1.0]
delta = [0.0, 1.0, 2.0]
seeds = [1]
threads_per_run = 1
parallel = 1
TOML
env -i PATH=/usr/bin:/bin HOME="$TMP" "${san[@]}" "$P/bin/crumble" sweep "$W/sweep.toml" >"$W/sweep.out" 2>&1 ||
  { cat "$W/sweep.out"; fail "installed crumble sweep failed"; }
[ "$(tail -n +2 "$W/sw/sweep.csv" | grep -c ',done,')" -eq 3 ] || fail "sweep.csv: not 3 runs done: $(cat "$W/sw/sweep.csv")"
[ -s "$W/sw/figures/fig4_fractal_dimension.png" ] || { cat "$W/sweep.out"; fail "no figures from the installed figures.py"; }
if grep -q "$SRC" "$W/sweep.out"; then fail "the sweep named the source tree: $(grep "$SRC" "$W/sweep.out")"; fi

# --- the Python module, installed ---------------------------------------------
if [ "$PYMODULE" != "ON" ]; then
  echo "install_test: Python module not built here: its part SKIPPED"
  exit 0
fi
SITE="$P/lib/python3/dist-packages"
ls "$SITE"/crumble/_crumble*.so >/dev/null 2>&1 || fail "no _crumble*.so in $SITE/crumble"
env -i PATH=/usr/bin:/bin HOME="$TMP" "${san[@]}" PYTHONPATH="$SITE" OMP_NUM_THREADS=1 "$PY" - "$SITE" "$project" "$commit" "$W/py" <<'PYEOF' ||
import json, os, sys
site, project, commit, out = sys.argv[1:]
import crumble
assert os.path.realpath(crumble.__file__) == os.path.realpath(os.path.join(site, "crumble", "__init__.py")), crumble.__file__
assert crumble.__version__ == project and crumble.__commit__ == commit, (crumble.__version__, crumble.__commit__)
case = crumble.from_dict({"sample": {"nx": 12, "ny": 12, "seed": 3}})  # no stages: the paper's three
assert [s["type"] for s in case.stages] == ["compress", "relax", "fracture"], case.stages
case.set("stage.relax.cycles", 0.25).set("stage.fracture.max_strain", 0.1)
x = crumble.Experiment(case, out, threads=1)
assert x.run() == 0
s = json.load(open(os.path.join(out, "summary.json")))
assert [st["type"] for st in s["stages"]] == ["compress", "relax", "fracture"]
assert s["crumble_commit"] == commit and s["particles"] == 144
print("installed module OK:", crumble.__file__)
PYEOF
  fail "the installed Python module"
echo "install_test: OK ($P)"
