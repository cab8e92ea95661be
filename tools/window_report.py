#!/usr/bin/python3
"""Where the fracture stage's saturation end stops for several windows, read from runs
whose fracture ran on to its strain limit (stage.fracture.end = "strain"; one row of
fracture_progress.csv every 0.01 of strain), and what the analysis gives there.

Usage: /usr/bin/python3 tools/window_report.py RUN_DIR... [--windows 0.04,0.08]
       [--growth 0.02] [--out FILE]

For each run and window W: the strain of the first row whose crack powders grew by at
most GROWTH of themselves over W (what stage.fracture.end = "saturation" with
saturation_strain = W stops at; the last row if never), with the crack powders, D_f,
fragments of >= 7 powders, the largest fragment's share and the share of the crack powders
in the lowest and highest tenth of the height there ('-' for rows of builds before that column); then the same at the
drop-or-saturation end, and the row at the strain limit. Markdown on stdout or FILE.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from readings_report import fnum, read_progress, row_at  # noqa: E402
from screening_report import write_text  # noqa: E402


def share(r, key):
    """A share of the crack powders; '-' for rows of older builds (no such column) or no cracks."""
    v = fnum(r.get(key))
    return "-" if v != v else f"{v:.2f}"


def cells(r, rows):
    limit = " (limit)" if r is rows[-1] else ""  # the rule never held before the last row
    return (f"{fnum(r['strain']):.2f}{limit} | {int(fnum(r['crack_powders']))} | {fnum(r['fractal_dimension']):.3f} | "
            f"{int(fnum(r['fragments_min_cluster']))} | {fnum(r['largest_fragment_fraction']):.3f} | "
            f"{share(r, 'crack_bottom_fraction')} / {share(r, 'crack_top_fraction')}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--windows", default="0.04,0.08")
    ap.add_argument("--growth", type=float, default=0.02)
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    try:
        windows = [float(w) for w in a.windows.split(",")]
    except ValueError:
        sys.exit(f"--windows {a.windows!r}: expected strains separated by commas, e.g. 0.04,0.08")
    if any(w <= 0 for w in windows):
        sys.exit(f"--windows {a.windows!r}: every window must be > 0")
    L = ["| run | end | strain | crack powders | D_f | fragments (>= 7) | largest fragment | bottom / top tenth |",
         "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for run in a.runs:
        path = os.path.join(run, "fracture_progress.csv")
        if not os.path.exists(path):
            sys.exit(f"{run}: no fracture_progress.csv (not a finished run directory)")
        rows = read_progress(run)
        if len(rows) < 2:
            sys.exit(f"{path}: fewer than two rows")
        name = os.path.basename(os.path.normpath(run))
        for w in windows:
            L.append(f"| {name} | saturation, window {w:g} | {cells(row_at(rows, 'sat', w, a.growth), rows)} |")
            L.append(f"| {name} | drop or saturation, window {w:g} | {cells(row_at(rows, 'either', w, a.growth), rows)} |")
        L.append(f"| {name} | strain limit | {cells(rows[-1], rows)} |")
    write_text("\n".join(L) + "\n", a.out)


if __name__ == "__main__":
    main()
