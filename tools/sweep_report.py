#!/usr/bin/python3
"""Markdown tables of a finished sweep (Figs. 4 and 5 in numbers).

Usage: /usr/bin/python3 tools/sweep_report.py SWEEP_DIR [--out FILE]

SWEEP_DIR holds the sweep's sweep.csv (one row per run) and breakpoints.csv (Delta_g
per chi with its bootstrap over seeds), as `crumble sweep` writes them. Prints, per
(chi, Delta), the mean ± sample standard deviation over seeds of D_f, S_f, the
six-contact fraction, crack powders, fragments of at least 7 powders, the largest
fragment and the strain the fracture stage ended at; then Delta_g per chi.
"""
import argparse
import csv
import math
import os
import statistics
import sys

COLUMNS = [  # (sweep.csv key, heading, format)
    ("fractal_dimension", "D_f", "{:.2f}"),
    ("free_area_fraction", "S_f", "{:.3f}"),
    ("six_contact_fraction", ">= 6 contacts", "{:.2f}"),
    ("crack_powders", "crack powders", "{:.0f}"),
    ("fragments_min_cluster", "fragments >= 7", "{:.1f}"),
    ("largest_fragment_fraction", "largest piece", "{:.2f}"),
]


def num(x):
    try:
        v = float(x)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def ms(values, fmt):
    v = [x for x in values if x is not None]
    if not v:
        return "-"
    if len(v) == 1:
        return fmt.format(v[0])
    return f"{fmt.format(statistics.mean(v))} ± {fmt.format(statistics.stdev(v))}"


def end_strain(row):
    """The strain the fracture stage ended at: the drop, the saturation or the limit."""
    ends = [s for s in (num(row.get("fractured_at_strain")), num(row.get("saturated_at_strain"))) if s is not None]
    return min(ends) if ends else None


def report(sweep_dir):
    with open(os.path.join(sweep_dir, "sweep.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "done"]
    if not rows:
        sys.exit(f"{sweep_dir}/sweep.csv: no finished run")
    points = {}
    for r in rows:
        points.setdefault((float(r["chi"]), float(r["delta"])), []).append(r)
    L = ["| chi | Delta | seeds | " + " | ".join(h for _, h, _ in COLUMNS) + " | fracture ended at strain |",
         "| --- | --- | --- | " + " | ".join("---" for _ in COLUMNS) + " | --- |"]
    for (chi, delta), rs in sorted(points.items()):
        cells = [ms([num(r[k]) for r in rs], fmt) for k, _, fmt in COLUMNS]
        ends = [end_strain(r) for r in rs]
        never = sum(1 for e in ends if e is None)
        end = ms(ends, "{:.3f}") + (f" ({never} at the limit)" if never else "")
        L.append(f"| {chi:g} | {delta:g} | {len(rs)} | " + " | ".join(cells) + f" | {end} |")
    bp_path = os.path.join(sweep_dir, "breakpoints.csv")
    if os.path.exists(bp_path):
        L += ["", "Delta_g (two-segment fit of the seed-mean S_f against Delta; bootstrap over seeds):", "",
              "| chi | Delta_g | bootstrap mean ± sd | 16th-84th percentile | slope left / right (per %) |",
              "| --- | --- | --- | --- | --- |"]
        with open(bp_path) as f:
            rows = list(csv.DictReader(f))
        shape = [b for b in rows if b.get("measure") and num(b.get("delta_aicc", "")) is not None]
        for b in rows:
            if b.get("measure") not in (None, "", "free_area_fraction"):
                continue  # the other measures' rows: the table below
            g = num(b["delta_g"])
            if g is None:
                L.append(f"| {float(b['chi']):g} | - (too few Delta values) | | | |")
                continue
            L.append(f"| {float(b['chi']):g} | {g:.2f} | {num(b['delta_g_boot_mean']):.2f} ± "
                     f"{num(b['delta_g_boot_sd']):.2f} | {num(b['delta_g_p16']):.2f}-{num(b['delta_g_p84']):.2f} | "
                     f"{num(b['slope_left']):.4f} / {num(b['slope_right']):.4f} |")
        if shape:
            L += ["", "Sudden or gradual (every seed's value against Delta: the two-segment fit against the best "
                  "polynomial of degree 1-3 by AICc; delta AICc > 0 favours the kink, > 2 clearly; kink share: "
                  "of the bootstrap resamples over seeds):", "",
                  "| measure | chi | delta AICc | smooth degree | kink share | breakpoint ± sd |",
                  "| --- | --- | --- | --- | --- | --- |"]
            for b in shape:
                L.append(f"| {b['measure']} | {float(b['chi']):g} | {num(b['delta_aicc']):.1f} | "
                         f"{b['smooth_degree']} | {num(b['kink_share']):.2f} | {num(b['kink_breakpoint']):.2f} ± "
                         f"{num(b['kink_breakpoint_sd']):.2f} |")
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_dir")
    ap.add_argument("--out", help="write the tables here (default: print them)")
    a = ap.parse_args()
    text = report(a.sweep_dir)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
