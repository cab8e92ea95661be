#!/usr/bin/python3
"""Draw the paper's Figs. 3, 4 and 5 (Matsui et al. 2010) from a crumble sweep.

Usage:
    /usr/bin/python3 tools/figures.py SWEEP_DIR [--formats png,svg]

Use Debian's /usr/bin/python3: it has python3-matplotlib and python3-numpy
(a pyenv `python3` earlier in PATH may not).

Inputs (all inside SWEEP_DIR):
  sweep.csv        chi,delta,seed,run_dir,status,particles,fractal_dimension,
                   fractal_fit_r2,free_area_fraction,mean_coordination,
                   crack_powders,crack_clusters,broken_contacts,wall_seconds
                   (chi and delta in percent, run_dir relative to SWEEP_DIR,
                   status "done" or "failed"; only done rows are used)
  breakpoints.csv  chi,delta_g,slope_left,slope_right,rms,points[,y_break,
                   delta_g_boot_mean,delta_g_boot_sd,delta_g_p16,delta_g_p84]
                   (two-segment fit of S_f against Delta, one row per chi, with
                   its bootstrap over seeds; optional - without it Fig. 5 has
                   no breakpoints)
  <run_dir>/crack_map.png  crack map of each run (optional, for Fig. 3)

Outputs (in SWEEP_DIR/figures/):
  fig4_fractal_dimension.<fmt>  D_f against Delta, one line per chi
  fig5_free_area.<fmt>          S_f against Delta, breakpoints Delta_g as "+"
  fig_fragments.<fmt>           fragments after fracture against Delta (when
                                sweep.csv has fragments_min_cluster)
  fig3_crack_maps.png           grid of crack maps, rows chi, columns Delta
                                (always PNG: it is a mosaic of raster images)

Means and error bars (sample standard deviation) are taken over the seeds of
each (chi, Delta); non-finite values (failed or empty fields) are skipped.
"""

import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed; must precede pyplot import
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

SWEEP_COLUMNS = ("chi", "delta", "seed", "run_dir", "status",
                 "fractal_dimension", "free_area_fraction")
BREAKPOINT_COLUMNS = ("chi", "delta_g", "slope_left", "slope_right")
SUPPORTED_FORMATS = ("png", "svg", "pdf")
FIGURE_DPI = 150

# Reproducible vector output (no timestamps, stable ids).
plt.rcParams["svg.hashsalt"] = "crumble-figures"


class FigureError(Exception):
    """A problem with the inputs that should end the program with a message."""


# --------------------------------------------------------------------------
# Reading the inputs
# --------------------------------------------------------------------------

def to_float(text):
    """Parse a CSV field as float; empty, 'nan', 'null', 'none', 'na' -> nan."""
    text = (text or "").strip()
    if text.lower() in ("", "nan", "null", "none", "na", "n/a", "-"):
        return math.nan
    try:
        return float(text)
    except ValueError:
        return math.nan


def key(value):
    """Hashable key for a chi/Delta value, robust to float round-off."""
    return round(value, 9)


def fmt_pct(value):
    """Compact number for labels: 1.0 -> '1', 1.40 -> '1.4'."""
    return f"{value:g}"


def read_csv(path, required):
    """Read a CSV file into a list of dicts, checking the required columns."""
    with open(path, newline="") as handle:
        reader = csv.DictReader(handle)
        header = [h.strip() for h in (reader.fieldnames or [])]
        missing = [c for c in required if c not in header]
        if missing:
            raise FigureError(f"{path}: missing column(s) {', '.join(missing)}")
        reader.fieldnames = header
        return [{k: (v or "").strip() for k, v in row.items() if k is not None}
                for row in reader]


def read_sweep(sweep_dir):
    """Return the done rows of sweep.csv with chi, delta, seed parsed."""
    path = os.path.join(sweep_dir, "sweep.csv")
    if not os.path.isfile(path):
        raise FigureError(f"{path} not found (is {sweep_dir} a sweep directory?)")
    runs = []
    for row in read_csv(path, SWEEP_COLUMNS):
        if row["status"].lower() != "done":
            continue
        chi, delta = to_float(row["chi"]), to_float(row["delta"])
        if not (math.isfinite(chi) and math.isfinite(delta)):
            continue
        row["chi"], row["delta"], row["seed"] = chi, delta, to_float(row["seed"])
        runs.append(row)
    if not runs:
        raise FigureError(f"{path} has no rows with status 'done'")
    return runs


def read_breakpoints(sweep_dir):
    """Return {chi key: (delta_g, slope_left, slope_right, y_break)}; {} if absent.

    y_break (the fitted S_f at the breakpoint) is NaN when the column is absent."""
    path = os.path.join(sweep_dir, "breakpoints.csv")
    if not os.path.isfile(path):
        print(f"warning: {path} not found; Fig. 5 drawn without breakpoints",
              file=sys.stderr)
        return {}
    table = {}
    for row in read_csv(path, BREAKPOINT_COLUMNS):
        if row.get("measure") not in (None, "", "free_area_fraction"):
            continue  # the rows of the other measures (sudden or gradual)
        chi = to_float(row["chi"])
        if math.isfinite(chi):
            table[key(chi)] = (to_float(row["delta_g"]),
                               to_float(row["slope_left"]),
                               to_float(row["slope_right"]),
                               to_float(row.get("y_break", "")),
                               to_float(row.get("delta_g_boot_sd", "")),
                               to_float(row.get("delta_g_p16", "")),
                               to_float(row.get("delta_g_p84", "")))
    return table


def seed_statistics(runs, column):
    """Per chi, the Delta values with mean, std and count of `column` over seeds.

    Returns {chi: (delta array, mean array, std array, count array)}, sorted by
    chi and Delta; (chi, Delta) pairs with no finite value are left out.
    """
    groups = {}
    for run in runs:
        value = to_float(run[column])
        if math.isfinite(value):
            groups.setdefault(key(run["chi"]), {}).setdefault(
                key(run["delta"]), []).append(value)
    stats = {}
    for chi in sorted(groups):
        deltas = sorted(groups[chi])
        values = [np.asarray(groups[chi][d]) for d in deltas]
        stats[chi] = (
            np.asarray(deltas, dtype=float),
            np.array([v.mean() for v in values]),
            np.array([v.std(ddof=1) if v.size > 1 else math.nan for v in values]),
            np.array([v.size for v in values]),
        )
    return stats


def chi_colours(runs):
    """One colour per chi, shared by all figures."""
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    chis = sorted({key(r["chi"]) for r in runs})
    return {chi: palette[i % len(palette)] for i, chi in enumerate(chis)}


# --------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------

def save(fig, out_dir, stem, formats):
    """Save `fig` as out_dir/stem.<fmt> for each format; return the paths."""
    paths = []
    for fmt in formats:
        path = os.path.join(out_dir, f"{stem}.{fmt}")
        metadata = {"Date": None} if fmt in ("svg", "pdf") else None
        fig.savefig(path, dpi=FIGURE_DPI, metadata=metadata)
        paths.append(path)
    plt.close(fig)
    return paths


def plot_per_chi(ax, stats, colours):
    """Draw mean-over-seeds lines with std error bars (only where seeds > 1).

    Returns the legend handles in chi order (matplotlib's own legend order
    puts plain lines before error-bar containers, so it cannot be relied on).
    """
    handles = []
    for chi, (delta, mean, std, count) in stats.items():
        label = rf"$\chi$ = {fmt_pct(chi)}%"
        if np.any(count > 1):
            handle = ax.errorbar(delta, mean, yerr=np.where(count > 1, std, np.nan),
                                 fmt="o-", ms=4, capsize=3, color=colours[chi],
                                 label=label)
        else:
            (handle,) = ax.plot(delta, mean, "o-", ms=4, color=colours[chi],
                                label=label)
        handles.append(handle)
    return handles


def figure_fractal_dimension(runs, colours, out_dir, formats):
    """Fig. 4: fractal dimension D_f of the cracks against Delta, per chi."""
    stats = seed_statistics(runs, "fractal_dimension")
    fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    for level in (1.0, 2.0):  # a line-like and a completely crumbled crack set
        ax.axhline(level, color="0.5", ls="--", lw=0.8, zorder=0)
    handles = plot_per_chi(ax, stats, colours)
    ax.set_xlabel(r"$\Delta$ [%]")
    ax.set_ylabel(r"fractal dimension $D_{\rm f}$ [-]")
    ax.set_title(r"Fig. 4: fractal dimension $D_{\rm f}$ versus $\Delta$")
    ax.set_ylim(bottom=min(0.9, ax.get_ylim()[0]), top=max(2.1, ax.get_ylim()[1]))
    if stats:
        ax.legend(handles=handles, loc="best", fontsize="small")
    else:
        ax.text(0.5, 0.5, "no finite D_f values", transform=ax.transAxes,
                ha="center", va="center")
    return save(fig, out_dir, "fig4_fractal_dimension", formats)


def figure_free_area(runs, breakpoints, colours, out_dir, formats):
    """Fig. 5: free area fraction S_f against Delta, per chi, with Delta_g.

    The breakpoint Delta_g is marked by "+" at S_f interpolated (linearly, on
    the seed-mean curve) at Delta_g; the fitted two segments are drawn through
    that point with the slopes of breakpoints.csv.
    """
    stats = seed_statistics(runs, "free_area_fraction")
    fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    handles = plot_per_chi(ax, stats, colours)
    labels = []  # each chi's line relabelled with its Delta_g
    for chi, (delta, mean, _std, _count) in stats.items():
        delta_g, slope_l, slope_r, y_break, g_sd, g_lo, g_hi = breakpoints.get(chi, (math.nan,) * 7)
        if not math.isfinite(delta_g):
            labels.append(rf"$\chi$ = {fmt_pct(chi)}%, $\Delta_{{\rm g}}$ = n/a")
            continue
        spread = rf" $\pm$ {g_sd:.2f}" if math.isfinite(g_sd) else ""
        labels.append(rf"$\chi$ = {fmt_pct(chi)}%, "
                      rf"$\Delta_{{\rm g}}$ = {delta_g:.2f}{spread}%")
        # The fit's own value at the breakpoint when known, else the data interpolated.
        s_g = y_break if math.isfinite(y_break) else float(np.interp(delta_g, delta, mean))
        colour = colours[chi]
        if math.isfinite(slope_l):
            x = np.array([delta[0], delta_g])
            ax.plot(x, s_g + slope_l * (x - delta_g), "-", lw=0.8, color=colour)
        if math.isfinite(slope_r):
            x = np.array([delta_g, delta[-1]])
            ax.plot(x, s_g + slope_r * (x - delta_g), "-", lw=0.8, color=colour)
        ax.plot(delta_g, s_g, "+", ms=14, mew=2, color=colour, zorder=5)
        if math.isfinite(g_lo) and math.isfinite(g_hi):  # bootstrap over seeds, 16-84%
            ax.errorbar([delta_g], [s_g], xerr=[[max(0.0, delta_g - g_lo)], [max(0.0, g_hi - delta_g)]],
                        fmt="none", ecolor=colour, elinewidth=1.5, capsize=4, zorder=5)
    # Generic legend entries for the breakpoint marker and the fit lines.
    handles += [Line2D([], [], ls="none", marker="+", ms=10, mew=2, color="0.3"),
                Line2D([], [], lw=0.8, color="0.3")]
    labels += [r"breakpoint $\Delta_{\rm g}$", "two-segment fit"]
    ax.set_xlabel(r"$\Delta$ [%]")
    ax.set_ylabel(r"free area fraction $S_{\rm f}$ [-]")
    ax.set_title(r"Fig. 5: fractional free volume $S_{\rm f}$ versus $\Delta$")
    if stats:
        ax.legend(handles, labels, loc="best", fontsize="small")
    else:
        ax.text(0.5, 0.5, "no finite S_f values", transform=ax.transAxes,
                ha="center", va="center")
    return save(fig, out_dir, "fig5_free_area", formats)


def figure_fragments(runs, colours, out_dir, formats):
    """Beyond the paper: pieces of the final contact network (>= min_cluster powders)."""
    if not runs or "fragments_min_cluster" not in runs[0]:
        return []
    stats = seed_statistics(runs, "fragments_min_cluster")
    fig, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    handles = plot_per_chi(ax, stats, colours)
    ax.set_xlabel(r"$\Delta$ [%]")
    ax.set_ylabel("fragments after fracture [-]")
    ax.set_title("Fragments (pieces of >= min_cluster powders) versus $\\Delta$")
    if stats:
        ax.legend(handles=handles, loc="best", fontsize="small")
    return save(fig, out_dir, "fig_fragments", formats)


def load_image(path, max_pixels=600):
    """Read a PNG with matplotlib, thinned so its long side is <= max_pixels."""
    image = plt.imread(path)
    step = max(1, int(math.ceil(max(image.shape[:2]) / max_pixels)))
    return image[::step, ::step]


def figure_crack_maps(runs, sweep_dir, out_dir):
    """Fig. 3: crack maps, rows chi and columns Delta, first seed of each.

    "First seed" is the lowest seed among the done runs of a (chi, Delta) that
    has a crack_map.png; a panel without any is left empty with "missing".
    """
    chis = sorted({key(r["chi"]) for r in runs})
    deltas = sorted({key(r["delta"]) for r in runs})
    chosen = {}  # (chi, delta) -> (seed, image path)
    for run in sorted(runs, key=lambda r: (math.isnan(r["seed"]), r["seed"])):
        cell = (key(run["chi"]), key(run["delta"]))
        path = os.path.join(sweep_dir, run["run_dir"], "crack_map.png")
        if cell not in chosen and run["run_dir"] and os.path.isfile(path):
            chosen[cell] = (run["seed"], path)

    # Panel shape from the first readable image (fallback 4:3).
    images = {}
    for cell, (_seed, path) in chosen.items():
        try:
            images[cell] = load_image(path)
        except (OSError, ValueError, SyntaxError) as err:
            print(f"warning: cannot read {path}: {err}", file=sys.stderr)
    aspect = 0.75
    if images:
        h, w = next(iter(images.values())).shape[:2]
        aspect = h / w
    panel_w = 2.6
    fig, axes = plt.subplots(len(chis), len(deltas), squeeze=False,
                             figsize=(panel_w * len(deltas),
                                      (panel_w * aspect + 0.35) * len(chis)),
                             layout="constrained")
    for i, chi in enumerate(chis):
        for j, delta in enumerate(deltas):
            ax = axes[i][j]
            cell = (chi, delta)
            ax.set_xticks([])
            ax.set_yticks([])
            title = rf"$\chi$ = {fmt_pct(chi)}%, $\Delta$ = {fmt_pct(delta)}%"
            if cell in images:
                ax.imshow(images[cell], interpolation="antialiased")
                seed = chosen[cell][0]
                if math.isfinite(seed):
                    title += f" (seed {seed:g})"
            else:
                ax.set_box_aspect(aspect)
                ax.text(0.5, 0.5, "missing", transform=ax.transAxes,
                        ha="center", va="center", color="0.4")
            ax.set_title(title, fontsize="small")
    fig.suptitle("Fig. 3: crack maps (black: powders of cracks)")
    path = os.path.join(out_dir, "fig3_crack_maps.png")
    fig.savefig(path, dpi=FIGURE_DPI)
    plt.close(fig)
    return [path]


# --------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------

def parse_args(argv):
    parser = argparse.ArgumentParser(
        description="Draw Figs. 3, 4, 5 of Matsui et al. 2010 from a crumble sweep.")
    parser.add_argument("sweep_dir", metavar="SWEEP_DIR",
                        help="directory with sweep.csv, breakpoints.csv and run dirs")
    parser.add_argument("--formats", default="png,svg",
                        help="comma-separated formats for Figs. 4 and 5 "
                             f"({', '.join(SUPPORTED_FORMATS)}; default png,svg)")
    args = parser.parse_args(argv)
    formats = [f.strip().lower().lstrip(".") for f in args.formats.split(",") if f.strip()]
    bad = [f for f in formats if f not in SUPPORTED_FORMATS]
    if bad or not formats:
        parser.error(f"--formats: unsupported {', '.join(bad) or '(empty)'}; "
                     f"choose from {', '.join(SUPPORTED_FORMATS)}")
    args.formats = list(dict.fromkeys(formats))  # de-duplicate, keep order
    return args


def main(argv=None):
    args = parse_args(argv)
    try:
        runs = read_sweep(args.sweep_dir)
        breakpoints = read_breakpoints(args.sweep_dir)
    except (FigureError, OSError, csv.Error) as err:
        print(f"figures.py: error: {err}", file=sys.stderr)
        return 1
    out_dir = os.path.join(args.sweep_dir, "figures")
    os.makedirs(out_dir, exist_ok=True)
    colours = chi_colours(runs)
    written = []
    written += figure_fractal_dimension(runs, colours, out_dir, args.formats)
    written += figure_free_area(runs, breakpoints, colours, out_dir, args.formats)
    written += figure_fragments(runs, colours, out_dir, args.formats)
    written += figure_crack_maps(runs, args.sweep_dir, out_dir)
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
