#!/usr/bin/python3
"""The transition study of a sweep: every measure against Delta, and sudden or gradual.

Usage:
    /usr/bin/python3 tools/transition_report.py SWEEP_DIR [--out DIR] [--boundary-cut 0.3]

Reads SWEEP_DIR/sweep.csv (one row per run) and SWEEP_DIR/breakpoints.csv (as
`crumble sweep` writes them) and writes into DIR (default SWEEP_DIR/transition/):
  transition_measures.png   one panel per measure: mean +- sample sd over the seeds
                            against Delta, one line per chi (filled markers: all runs;
                            open: the runs that do not fail along a boundary layer),
                            the kink's breakpoint per chi as a vertical band
                            (breakpoint +- its bootstrap sd; solid where delta AICc > 2,
                            the kink clearly favoured; dotted otherwise)
  transition.md             per measure and chi: delta AICc (two-segment line with a
                            free breakpoint against the best polynomial of degree 1-3,
                            analysis/kink_or_smooth.hpp), the kink's share of the
                            bootstrap over seeds, the breakpoint +- sd and S_f's Delta_g
                            (the paper's); the same test on the runs that do not fail along
                            a boundary layer (with the crumble module importable); then,
                            per chi and Delta, the runs and how many failed along one.

A run "fails along a boundary layer" when crack_bottom_fraction or crack_top_fraction
(the share of its crack powders in the lowest or highest tenth of the sample) is above
--boundary-cut. Use Debian's /usr/bin/python3 (matplotlib, numpy).
"""
import argparse
import csv
import math
import os
import statistics
import sys

# (sweep.csv key, label, log scale)
MEASURES = [
    ("fractal_dimension", "D_f", False),
    ("free_area_fraction", "S_f", False),
    ("six_contact_fraction", "six-contact share", False),
    ("crack_powders", "crack powders", False),
    ("fragments_min_cluster", "fragments >= 7", False),
    ("psi6_global", "psi_6 global magnitude", False),
    ("crystalline_fraction", "crystalline share", False),
    ("local_free_area_sd", "local free area sd", False),
    ("large_hole_fraction", "large-hole share", False),
    ("coordination_excess", "z - z_iso", False),
    ("d2min_prepeak_mean", "D2_min before the peak", True),
    ("d2min_prepeak_rearranging", "rearranging share before the peak", False),
    ("d2min_prepeak_corr_length", "D2_min corr. length (diam.)", False),
    ("nonaffine_prepeak_zero", "non-affine displ. first zero, before the peak (diam.)", False),
    ("nonaffine_relax_zero", "non-affine displ. first zero, relaxation (diam.)", False),
    ("shear_modulus_relax", "shear modulus, relaxation", False),
    ("prefracture_damaged_fraction", "damaged before the fracture", False),
]


def num(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return math.nan
    return v


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def boundary_failure(row, cut):
    """True when most of a run's crack lies in the lowest or highest tenth."""
    b, t = num(row.get("crack_bottom_fraction")), num(row.get("crack_top_fraction"))
    return (math.isfinite(b) and b > cut) or (math.isfinite(t) and t > cut)


def seed_stats(runs, key):
    """{chi: [(delta, mean, sd, n)]} over the seeds, non-finite values skipped."""
    by = {}
    for r in runs:
        v = num(r.get(key))
        if math.isfinite(v):
            by.setdefault(num(r["chi"]), {}).setdefault(num(r["delta"]), []).append(v)
    out = {}
    for chi, byd in sorted(by.items()):
        out[chi] = [(d, statistics.fmean(v), statistics.stdev(v) if len(v) > 1 else 0.0, len(v))
                    for d, v in sorted(byd.items())]
    return out


def kinks(breakpoints):
    """{(measure, chi): row} of breakpoints.csv ("free_area_fraction" where measure is absent)."""
    out = {}
    for r in breakpoints:
        out[(r.get("measure") or "free_area_fraction", num(r["chi"]))] = r
    return out


def fmt(v, spec):
    return spec.format(v) if math.isfinite(v) else "-"


def verdict_table(kink_rows, chis):
    lines = ["| measure | chi | delta AICc | smooth degree | kink share | breakpoint | Delta_g (two-segment, bootstrap) | verdict |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for key, label, _ in MEASURES:
        for chi in chis:
            r = kink_rows.get((key, chi))
            if r is None:
                continue
            daic, share = num(r.get("delta_aicc")), num(r.get("kink_share"))
            kb, kbsd = num(r.get("kink_breakpoint")), num(r.get("kink_breakpoint_sd"))
            dg, dgsd = num(r.get("delta_g_boot_mean")), num(r.get("delta_g_boot_sd"))
            if not math.isfinite(daic):
                word = "too few points"
            elif daic > 2 and share > 0.5:
                word = "sudden (kink)"
            elif daic > 0:
                word = "kink weakly favoured"
            else:
                word = "gradual (smooth)"
            lines.append(f"| {label} | {chi:g} | {fmt(daic, '{:.1f}')} | {r.get('smooth_degree') or '-'} | "
                         f"{fmt(share, '{:.2f}')} | {fmt(kb, '{:.2f}')} ± {fmt(kbsd, '{:.2f}')} | "
                         f"{fmt(dg, '{:.2f}')} ± {fmt(dgsd, '{:.2f}')} | {word} |")
    return lines


def interior_verdicts(interior, chis):
    """Sudden or gradual on the runs that do not fail along a boundary layer, with the
    crumble module's kink_or_smooth (None when the module is not importable)."""
    try:
        import crumble
    except ImportError:
        return None
    import numpy as np
    lines = ["| measure | chi | runs | delta AICc | kink share | breakpoint | verdict |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for key, label, _ in MEASURES:
        for chi in chis:
            pts = [(num(r["delta"]), num(r.get(key))) for r in interior if num(r["chi"]) == chi]
            pts = [(d, v) for d, v in pts if math.isfinite(v)]
            if len(pts) < 9 or len({d for d, _ in pts}) < 4:
                continue
            k = crumble.kink_or_smooth(np.array([d for d, _ in pts]), np.array([v for _, v in pts]), bootstrap=200)
            daic, share = k["delta_aicc"], k.get("kink_share", math.nan)
            word = "sudden (kink)" if daic > 2 and share > 0.5 else "kink weakly favoured" if daic > 0 else "gradual (smooth)"
            lines.append(f"| {label} | {chi:g} | {len(pts)} | {daic:.1f} | {share:.2f} | {k['breakpoint']:.2f} ± "
                         f"{k.get('breakpoint_sd', math.nan):.2f} | {word} |")
    return lines


def runs_table(done, failed, cut):
    by = {}
    for r in done:
        k = (num(r["chi"]), num(r["delta"]))
        n, nb = by.get(k, (0, 0))
        by[k] = (n + 1, nb + (1 if boundary_failure(r, cut) else 0))
    lines = [f"| chi | Delta | runs done | failed along a boundary layer (> {cut:g} of the crack in the lowest or highest tenth) |",
             "| --- | --- | --- | --- |"]
    for (chi, d), (n, nb) in sorted(by.items()):
        lines.append(f"| {chi:g} | {d:g} | {n} | {nb} |")
    if failed:
        lines.append(f"\nRuns not done (failed or not yet run): {len(failed)}.")
    return lines


def figure(done, interior, kink_rows, out_png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    shown = [m for m in MEASURES if seed_stats(done, m[0])]
    cols = 3
    rows = max(1, math.ceil(len(shown) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    chis = sorted({num(r["chi"]) for r in done})
    colours = {c: plt.cm.viridis(i / max(1, len(chis) - 1)) for i, c in enumerate(chis)}
    for ax, (key, label, log) in zip(axes.flat, shown):
        for sub, filled in ((done, True), (interior, False)):
            for chi, pts in seed_stats(sub, key).items():
                d = [p[0] for p in pts]
                m = [p[1] for p in pts]
                s = [p[2] for p in pts]
                ax.errorbar(d, m, yerr=s, color=colours[chi], marker="o", ms=3.5, lw=1.0 if filled else 0.6,
                            ls="-" if filled else ":", mfc=colours[chi] if filled else "none", capsize=2,
                            label=f"chi {chi:g}%" if filled else None)
        for chi in chis:
            r = kink_rows.get((key, chi))
            if r is None:
                continue
            kb, kbsd, daic = num(r.get("kink_breakpoint")), num(r.get("kink_breakpoint_sd")), num(r.get("delta_aicc"))
            if math.isfinite(kb):
                ax.axvline(kb, color=colours[chi], ls="-" if daic > 2 else ":", lw=0.9)
                if math.isfinite(kbsd) and daic > 2:
                    ax.axvspan(kb - kbsd, kb + kbsd, color=colours[chi], alpha=0.12, lw=0)
        if log:
            ax.set_yscale("log")
        ax.set_title(label, fontsize=9)
        ax.set_xlabel("Delta (%)", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(shown):]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def report(sweep_dir, out_dir, cut, draw=True):
    rows = read_rows(os.path.join(sweep_dir, "sweep.csv"))
    done = [r for r in rows if r.get("status") == "done"]
    failed = [r for r in rows if r.get("status") != "done"]
    if not done:
        raise SystemExit(f"transition_report: no finished run in {sweep_dir}/sweep.csv")
    bp_path = os.path.join(sweep_dir, "breakpoints.csv")
    kink_rows = kinks(read_rows(bp_path)) if os.path.exists(bp_path) else {}
    interior = [r for r in done if not boundary_failure(r, cut)]
    chis = sorted({num(r["chi"]) for r in done})
    os.makedirs(out_dir, exist_ok=True)
    md = [f"# Transition study of {os.path.basename(os.path.normpath(sweep_dir))}", "",
          f"{len(done)} runs done, {len(interior)} of them not failing along a boundary layer "
          f"(cut {cut:g}); made by `tools/transition_report.py`.", "",
          "## Sudden or gradual, per measure (all runs)", ""]
    md += verdict_table(kink_rows, chis)
    iv = interior_verdicts(interior, chis)
    if iv is not None:
        md += ["", f"## Sudden or gradual, the runs that do not fail along a boundary layer ({len(interior)})", ""]
        md += iv if len(iv) > 2 else ["Too few such runs for the test (it needs 9 runs over 4 Delta values per chi)."]
    md += ["", "## Runs per point", ""]
    md += runs_table(done, failed, cut)
    with open(os.path.join(out_dir, "transition.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    if draw:
        figure(done, interior, kink_rows, os.path.join(out_dir, "transition_measures.png"))
    return md


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out", help="output directory (default SWEEP_DIR/transition)")
    ap.add_argument("--boundary-cut", type=float, default=0.3,
                    help="a run fails along a boundary layer above this share of its crack in the lowest or highest tenth")
    ap.add_argument("--no-figure", action="store_true", help="the Markdown only")
    a = ap.parse_args(argv)
    if not 0.0 < a.boundary_cut <= 1.0:
        ap.error(f"--boundary-cut {a.boundary_cut}: must be in (0, 1]")
    out = a.out or os.path.join(a.sweep_dir, "transition")
    md = report(a.sweep_dir, out, a.boundary_cut, draw=not a.no_figure)
    print("\n".join(md))
    print(f"\nwritten: {out}/transition.md" + ("" if a.no_figure else f", {out}/transition_measures.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
