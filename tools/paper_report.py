#!/usr/bin/python3
"""One row per run: the packing, the fracture at the default end, and the slabs beside
the layers before and after the relaxation. The table of docs/results/paper_200x200/.

Usage: /usr/bin/python3 tools/paper_report.py RUN_DIR... [--window 0.04] [--growth 0.02]
       [--slab 2] [--means] [--out FILE]

Per run: Delta and seed (summary.json's parameters), the relaxation's cycles (config.toml), S_f and the
six-contact fraction after the relaxation (summary.json); then, from
fracture_progress.csv, the row where the default fracture end (the shear-force drop or
the saturation of the crack powders, whichever first) stops, so that runs whose fracture
ran on to strain 0.3 read the same as runs stopped there: its strain (and whether the
drop or the saturation stopped it there, or the strain limit), crack powders, D_f,
fragments of >= 7 powders and the share of the crack powders in the lowest and highest
tenth ('-' for rows of builds before that column); then the area fraction of the second
slab from the bottom and from the top (beside the black and the gray layer; SLAB mean
diameters thick, tools/density_profile.py) after compression and after relaxation, and
the bulk after relaxation, from snapshots/end_compress_*.dump and end_relax_*.dump
('-' without them). With --means, a second table: per Delta, the mean ± standard
deviation over its runs (seeds) of the packing and of the fracture at the default end.
Markdown on stdout or FILE.
"""
import argparse
import glob
import json
import os
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from density_profile import slab_profile  # noqa: E402
from readings_report import fnum, read_progress, row_at  # noqa: E402
from screening_report import write_text  # noqa: E402
from sweep_report import ms  # noqa: E402
from window_report import share  # noqa: E402


def slab_pair(run, stage, slab):
    """(2nd slab from the bottom, 2nd from the top, bulk) of the stage-end dump, or None."""
    dumps = sorted(glob.glob(os.path.join(run, "snapshots", f"end_{stage}_*.dump")))
    if not dumps:
        return None
    try:
        _, _, bottom, top, bulk = slab_profile(dumps[-1], slab)
    except ValueError:  # under 11 slabs high
        return None
    return bottom[1], top[1], bulk


def relax_cycles(run):
    """stage.relax.cycles of the run's resolved config.toml, or None."""
    try:
        with open(os.path.join(run, "config.toml"), "rb") as f:
            stages = tomllib.load(f).get("stage", [])
    except (OSError, tomllib.TOMLDecodeError):
        return None
    return next((st.get("cycles") for st in stages if st.get("type") == "relax"), None)


def end_kind(summary, r, rows):
    """How the default end stops at row r: 'drop', 'saturated', or 'limit' (neither held
    before the strain limit ended the run)."""
    last = (summary.get("stages") or [{}])[-1].get("end", "")
    if r is rows[-1] and last.startswith("strain limit"):
        return "limit"
    return "drop" if r.get("fractured") == "1" else "saturated"


def cell(v, fmt="{:.3f}"):
    return "-" if v is None or v != v else fmt.format(v)


MEANS = [("S_f", "{:.4f}"), ("six-contact", "{:.2f}"), ("D_f", "{:.2f}"), ("crack powders", "{:,.0f}"),
         ("share in the lowest tenth", "{:.2f}"), ("fragments >= 7", "{:.0f}"), ("largest piece", "{:.2f}")]


def means_table(by_delta):
    """Markdown: one row per Delta, mean ± sd (n - 1) of each MEANS column over its runs."""
    L = ["| Delta | runs | " + " | ".join(m[0] for m in MEANS) + " |", "| --- | --- |" + " --- |" * len(MEANS)]
    for delta in sorted(by_delta, key=float):
        runs = by_delta[delta]
        cells = []
        for k, (_, fmt) in enumerate(MEANS):
            v = [r[k] for r in runs if r[k] is not None and r[k] == r[k]]  # nan: not known
            cells.append(ms(v, fmt) + ("" if len(v) in (0, 1, len(runs)) else f" ({len(v)} runs)"))
        L.append(f"| {delta} | {len(runs)} | " + " | ".join(cells) + " |")
    return L


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--window", type=float, default=0.04)
    ap.add_argument("--growth", type=float, default=0.02)
    ap.add_argument("--slab", type=float, default=2.0)
    ap.add_argument("--means", action="store_true", help="also the mean ± sd per Delta over its runs")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    if a.window <= 0 or a.growth < 0 or a.slab <= 0:
        sys.exit("--window and --slab must be > 0, --growth >= 0")
    L = ["| run | Delta | seed | cycles | S_f | six-contact | end strain | crack powders | D_f | fragments >= 7 | "
         "bottom / top tenth | black side: compressed -> relaxed | gray side: compressed -> relaxed | bulk relaxed |",
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    by_delta = {}
    for run in a.runs:
        sp, pp = os.path.join(run, "summary.json"), os.path.join(run, "fracture_progress.csv")
        if not os.path.exists(sp) or not os.path.exists(pp):
            sys.exit(f"{run}: no summary.json and fracture_progress.csv (not a finished run directory)")
        with open(sp) as f:
            s = json.load(f)
        par = s.get("parameters", {})
        cycles = relax_cycles(run)
        rows = read_progress(run)
        if len(rows) < 2:
            sys.exit(f"{pp}: fewer than two rows")
        r = row_at(rows, "either", a.window, a.growth)
        c, x = slab_pair(run, "compress", a.slab), slab_pair(run, "relax", a.slab)
        black = f"{cell(c and c[0])} -> {cell(x and x[0])}"
        gray = f"{cell(c and c[1])} -> {cell(x and x[1])}"
        L.append(f"| {os.path.basename(os.path.normpath(run))} | {par.get('sample.delta', '-')} | "
                 f"{par.get('sample.seed', '-')} | {cycles if cycles is not None else '-'} | "
                 f"{cell(s.get('free_area_fraction'), '{:.4f}')} | {cell(s.get('six_contact_fraction'), '{:.2f}')} | "
                 f"{fnum(r['strain']):.2f} ({end_kind(s, r, rows)}) | {int(fnum(r['crack_powders']))} | "
                 f"{fnum(r['fractal_dimension']):.3f} | {int(fnum(r['fragments_min_cluster']))} | "
                 f"{share(r, 'crack_bottom_fraction')} / {share(r, 'crack_top_fraction')} | {black} | {gray} | "
                 f"{cell(x and x[2])} |")
        by_delta.setdefault(str(par.get("sample.delta", "-")), []).append(  # MEANS' columns (nan: not known)
            (s.get("free_area_fraction"), s.get("six_contact_fraction"), fnum(r["fractal_dimension"]),
             fnum(r["crack_powders"]), fnum(r.get("crack_bottom_fraction")), fnum(r["fragments_min_cluster"]),
             fnum(r.get("largest_fragment_fraction"))))
    if a.means:
        L += ["", "Over the runs of each Delta (mean ± standard deviation):", ""] + means_table(by_delta)
    write_text("\n".join(L) + "\n", a.out)


if __name__ == "__main__":
    main()
