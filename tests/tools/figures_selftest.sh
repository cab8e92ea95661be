#!/usr/bin/env bash
# Self-test of tools/figures.py: build a synthetic sweep directory
# (2 chi x 4 Delta x 2 seeds, one failed run, one missing crack map),
# draw the figures and check the three PNGs; also check the error exits.
# Usage: tests/tools/figures_selftest.sh   (from any working directory)
set -uo pipefail

PY=/usr/bin/python3   # Debian's interpreter, which has matplotlib and numpy
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SCRIPT="$REPO/tools/figures.py"

fail() { echo "figures_selftest: FAIL: $*" >&2; exit 1; }

[ -x "$PY" ] || fail "$PY not found"
[ -f "$SCRIPT" ] || fail "$SCRIPT not found"

TMP="$(mktemp -d "${TMPDIR:-/tmp}/figures_selftest.XXXXXX")" || fail "mktemp failed"
if [ -z "${KEEP_TMP:-}" ]; then
  trap 'rm -rf "$TMP"' EXIT
else
  echo "figures_selftest: keeping $TMP"
fi
SWEEP="$TMP/sweep"
mkdir -p "$SWEEP"

# --- synthetic inputs, written by matplotlib itself -------------------------
"$PY" - "$SWEEP" <<'PYEOF' || fail "could not build the synthetic sweep"
import csv, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sweep = sys.argv[1]
rng = np.random.default_rng(7)
header = ["chi", "delta", "seed", "run_dir", "status", "particles",
          "fractal_dimension", "fractal_fit_r2", "free_area_fraction",
          "mean_coordination", "crack_powders", "crack_clusters",
          "broken_contacts", "wall_seconds"]
rows = []
for chi, dg in ((1.0, 1.0), (2.0, 2.0)):
    for delta in (0.0, 1.0, 2.0, 3.0):
        for seed in (1, 2):
            run_dir = f"runs/chi{chi:g}_d{delta:g}_s{seed}"
            df = 1.4 + max(0.0, delta - dg) * 0.3 + rng.normal(0, 0.05)
            sf = 0.10 + 0.002 * delta + max(0.0, delta - dg) * 0.02 + rng.normal(0, 0.001)
            rows.append([chi, delta, seed, run_dir, "done", 4096, f"{df:.4f}",
                         "0.99", f"{sf:.5f}", "5.8", 300, 12, 400, 1.5])
            # crack map: grey powders, black crack powders
            if (chi, delta, seed) == (2.0, 3.0, 1):
                continue
            os.makedirs(os.path.join(sweep, run_dir))
            fig, ax = plt.subplots(figsize=(2, 1.6), dpi=60)
            x, y = rng.uniform(0, 1, 80), rng.uniform(0, 0.8, 80)
            ax.scatter(x, y, s=20, c=np.where(y < 0.2 + 0.1 * delta, "k", "0.8"))
            ax.set_axis_off()
            fig.savefig(os.path.join(sweep, run_dir, "crack_map.png"))
            plt.close(fig)
# a failed run with empty/nan fields (must be ignored)
rows.append([1.0, 1.5, 1, "runs/failed", "failed", "", "nan", "", "null",
             "", "", "", "", ""])
# (chi 2, Delta 3) has no seed-1 map, so figures.py should show seed 2;
# (chi 1, Delta 3) has no map at all, so its panel should read "missing".
import shutil
for seed in (1, 2):
    shutil.rmtree(os.path.join(sweep, f"runs/chi1_d3_s{seed}"))
with open(os.path.join(sweep, "sweep.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(header)
    w.writerows(rows)
with open(os.path.join(sweep, "breakpoints.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["chi", "delta_g", "slope_left", "slope_right", "rms", "points"])
    w.writerow([1.0, 1.1, 0.002, 0.022, 0.001, 8])
    w.writerow([2.0, 1.9, 0.002, 0.022, 0.001, 8])
PYEOF

# --- run the tool ------------------------------------------------------------
OUT="$TMP/stdout.txt"
(cd "$TMP" && "$PY" "$SCRIPT" "$SWEEP" --formats png,svg) >"$OUT" 2>"$TMP/stderr.txt" \
  || { cat "$TMP/stderr.txt" >&2; fail "figures.py exited non-zero"; }

for name in fig4_fractal_dimension.png fig5_free_area.png fig3_crack_maps.png \
            fig4_fractal_dimension.svg fig5_free_area.svg; do
  f="$SWEEP/figures/$name"
  [ -s "$f" ] || fail "$name missing or empty"
  grep -qF "$f" "$OUT" || fail "$name not printed on stdout"
  case "$name" in
    *.png)
      sig="$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')"
      [ "$sig" = "89504e470d0a1a0a" ] || fail "$name does not start with the PNG signature" ;;
    *.svg)
      grep -q "<svg" "$f" || fail "$name is not an SVG" ;;
  esac
done

# --- error exits ---------------------------------------------------------------
EMPTY="$TMP/empty"
mkdir -p "$EMPTY"
if "$PY" "$SCRIPT" "$EMPTY" >/dev/null 2>"$TMP/err1.txt"; then
  fail "figures.py succeeded without sweep.csv"
fi
grep -q "sweep.csv" "$TMP/err1.txt" || fail "no clear message for a missing sweep.csv"

head -1 "$SWEEP/sweep.csv" >"$EMPTY/sweep.csv"
echo "1,0,1,runs/x,failed,,,,,,,,," >>"$EMPTY/sweep.csv"
if "$PY" "$SCRIPT" "$EMPTY" >/dev/null 2>"$TMP/err2.txt"; then
  fail "figures.py succeeded with no done rows"
fi
grep -q "done" "$TMP/err2.txt" || fail "no clear message for a sweep without done rows"

echo "figures_selftest: OK"
exit 0
