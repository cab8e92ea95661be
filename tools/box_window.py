#!/usr/bin/python3
"""D_f of finished runs read through another box-counting window, beside the default one.

Usage: /usr/bin/python3 tools/box_window.py RUN_DIR... [--exe crumble] [--scratch DIR]
       [--min-size 1,0.5,0.125] [--min-occupancy 0] [--out FILE]

For each run directory with checkpoint_end_fracture.bin: copies config.toml,
summary.json, log.txt and that checkpoint to SCRATCH/minM_occO/NAME (the run itself is
not touched), runs `crumble analyze` there with analysis.box_min_size = MIN_SIZE (mean
diameters) and analysis.box_min_occupancy = MIN_OCCUPANCY, and reads both D_f. The
default reading (boxes from one diameter, fitted where occupied boxes hold >= 8 crack
powders) is the scaling range of the crack set; MIN_SIZE 0.125 and MIN_OCCUPANCY 0 count
boxes down to an eighth of a diameter and fit every size, as a box count of a crack map
drawn with 8 pixels per diameter would. MIN_SIZE may list several values (one column
each). Prints one row per run, then the mean ± sample standard deviation per (chi, Delta). Markdown on stdout or FILE.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from screening_report import write_text  # noqa: E402
from sweep_report import ms  # noqa: E402
import reanalyze as tools_reanalyze  # noqa: E402


def reanalyze(run, scratch, exe, min_size, min_occupancy):
    """One run through one window: (summary.json before, after)."""
    dst = os.path.join(scratch, f"min{min_size:g}_occ{min_occupancy:g}", os.path.basename(os.path.normpath(run)))
    base, other = tools_reanalyze.reanalyze(run, dst, exe, [f"analysis.box_min_size={min_size}",
                                                            f"analysis.box_min_occupancy={min_occupancy}"],
                                            checkpoints="checkpoint_end_fracture.bin")
    if other.get("crack_powders") != base.get("crack_powders"):
        sys.exit(f"{run}: the reanalysis found {other.get('crack_powders')} crack powders, "
                 f"summary.json {base.get('crack_powders')} (another build's analysis?)")
    return base, other


def f3(x):
    return "-" if x is None else f"{x:.3f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--exe", default="crumble")
    ap.add_argument("--scratch", default="runs/box_window")
    ap.add_argument("--min-size", default="0.125", help="comma-separated: one window per value")
    ap.add_argument("--min-occupancy", type=float, default=0.0)
    ap.add_argument("--out")
    ap.add_argument("--figure", help="also Fig. 4 through the default, the first and the last window, side by side (PNG)")
    a = ap.parse_args(argv)
    sizes = [float(x) for x in a.min_size.split(",")]
    rows = []
    for run in a.runs:
        if not os.path.exists(os.path.join(run, "checkpoint_end_fracture.bin")):
            print(f"skipped {run}: no checkpoint_end_fracture.bin", file=sys.stderr)
            continue
        got = [reanalyze(run, a.scratch, a.exe, m, a.min_occupancy) for m in sizes]
        base = got[0][0]
        rows.append((run, base["parameters"], base.get("crack_powders"), base.get("fractal_dimension"),
                     [o.get("fractal_dimension") for _, o in got]))
    if not rows:
        sys.exit("no run with checkpoint_end_fracture.bin")
    heads = [f"from {m:g} d" for m in sizes]
    L = [f"D_f through the default window (boxes from one diameter, fitted where the occupied boxes hold "
         f">= 8 crack powders) and through windows from MIN_SIZE mean diameters with occupancy >= "
         f"{a.min_occupancy:g}, fitted up to half the crack set's extent.", "",
         "| run | chi | Delta | seed | crack powders | default | " + " | ".join(heads) + " |",
         "| --- " * (6 + len(sizes)) + "|"]
    points = {}
    for run, par, n, d0, ds in rows:
        key = (par["contact.chi"], par["sample.delta"])
        points.setdefault(key, []).append([d0] + ds)
        L.append(f"| {os.path.basename(os.path.normpath(run))} | {key[0]:g} | {key[1]:g} | {par['sample.seed']} | "
                 f"{n} | {f3(d0)} | " + " | ".join(f3(d) for d in ds) + " |")
    L += ["", "Mean ± sample standard deviation over the runs of each point:", "",
          "| chi | Delta | runs | default | " + " | ".join(heads) + " |", "| --- " * (4 + len(sizes)) + "|"]
    for (chi, delta), v in sorted(points.items()):
        cols = [ms([r[k] for r in v], "{:.2f}") for k in range(1 + len(sizes))]
        L.append(f"| {chi:g} | {delta:g} | {len(v)} | " + " | ".join(cols) + " |")
    write_text("\n".join(L) + "\n", a.out)
    if a.figure:
        figure(rows, sizes, a.min_occupancy, a.figure)


def figure(rows, sizes, min_occupancy, path):
    """Fig. 4 through the default window and the first and last of SIZES, side by side:
    D_f against Delta per chi, mean ± sd over seeds."""
    import figures  # matplotlib (Agg), and Fig. 4's own per-chi drawing
    plt = figures.plt
    picks = sorted({0, len(sizes) - 1})
    runs = []
    for _, par, _, d0, ds in rows:
        r = {"chi": float(par["contact.chi"]), "delta": float(par["sample.delta"]),
             "default": "nan" if d0 is None else str(d0)}
        for k in picks:
            r[f"w{k}"] = "nan" if ds[k] is None else str(ds[k])
        runs.append(r)
    colours = figures.chi_colours(runs)
    cols = ["default"] + [f"w{k}" for k in picks]
    titles = ["default: from 1 d, >= 8 powders per box"] + \
        [f"from {sizes[k]:g} d, occupancy >= {min_occupancy:g}" for k in picks]
    fig, axes = plt.subplots(1, len(cols), figsize=(5.2 * len(cols), 4.4), layout="constrained", sharey=True)
    for ax, col, title in zip(axes, cols, titles):
        ax.axhspan(1.2, 1.6, color="0.9", zorder=0)  # the paper's D_f for Delta < 1
        ax.axhline(2.0, color="0.5", ls="--", lw=0.8, zorder=0)
        handles = figures.plot_per_chi(ax, figures.seed_statistics(runs, col), colours)
        ax.set_xlabel(r"$\Delta$ [%]")
        ax.set_title(title, fontsize="medium")
    axes[0].set_ylabel(r"$D_{\rm f}$ [-] (grey: the paper's 1.2-1.6 for $\Delta$ < 1)")
    axes[0].set_ylim(0.8, 2.1)
    axes[-1].legend(handles=handles, loc="lower right", fontsize="small")
    fig.savefig(path, dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    main()
