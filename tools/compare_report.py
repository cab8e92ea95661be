#!/usr/bin/python3
"""The paper's claims scored for a few sets of runs side by side (one reading against
another at the same point), with the same scores as tools/screening_report.py.

Usage: /usr/bin/python3 tools/compare_report.py NAME=DIR [NAME=DIR ...] [--out FILE]

Each DIR holds runs named chiC_deltaD_seedS/ (a sweep's output directory); only the
screening's points chi in {1, 3, 5} x Delta in {0, 1, 3} are read, so a full sweep can
stand beside a 27-run comparison point. Then where the cracks are: the share of the crack
powders in the lowest and the highest tenth of the sample per Delta, over chi and seeds
(failure along a boundary layer). Then the damage before the fracture: the share of
the free powders that lost a contact of the formed network before the fracture began
(summary.json's prefracture_damaged_fraction, in percent), per point; the order at the
fracture's start (crystalline fraction, global psi_6, large holes). Last, what each
set costs: the mean steps and simulated time of each stage over its runs.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from screening_report import CLAIMS, ms, named_dirs, read_runs, scores, vals, write_text  # noqa: E402

POINTS = [(c, d) for c in (1.0, 3.0, 5.0) for d in (0.0, 1.0, 3.0)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sets", nargs="+", metavar="NAME=DIR")
    ap.add_argument("--out", default="-")
    a = ap.parse_args(argv)
    data = {}
    for name, path in named_dirs(ap, a.sets, "NAME"):
        runs = {k: v for k, v in read_runs(path).items() if k in POINTS}
        if not runs:
            sys.exit(f"{path}: no runs at chi 1, 3, 5 x Delta 0, 1, 3")
        data[name] = runs
    L = ["| set | seeds | " + " | ".join(c for c, _ in CLAIMS) + " |", "| --- | --- | " + " | ".join("---" for _ in CLAIMS) + " |"]
    for name, runs in data.items():
        sc = scores(runs, sorted({c for c, _ in runs}))
        seeds = sorted({len(v) for v in runs.values()})
        L.append(f"| {name} | {seeds} | " + " | ".join(ms(sc[c]) for c, _ in CLAIMS) + " |")
    L += ["", "Claims: " + "; ".join(f"**{c}** {t}" for c, t in CLAIMS), "",
          "| chi | Delta | " + " | ".join(f"{n}: D_f / S_f / six / cracks" for n in data) + " |",
          "| --- | --- | " + " | ".join("---" for _ in data) + " |"]
    for c, d in POINTS:
        cells = []
        for runs in data.values():
            cells.append(" / ".join(ms(vals(runs, c, d, k)) for k in
                                    ("fractal_dimension", "free_area_fraction", "six_contact_fraction", "crack_powders")))
        L.append(f"| {c:g} | {d:g} | " + " | ".join(cells) + " |")
    # Where the cracks are: lowest / highest tenth, pooled over chi and seeds per Delta.
    deltas = sorted({d for _, d in POINTS})
    L += ["", "| set | " + " | ".join(f"Delta {d:g}: bottom / top tenth" for d in deltas) + " |",
          "| --- | " + " | ".join("---" for _ in deltas) + " |"]
    for name, runs in data.items():
        chis = sorted({c for c, _ in runs})
        cells = []
        for d in deltas:
            b = [x for c in chis for x in vals(runs, c, d, "crack_bottom_fraction")]
            t = [x for c in chis for x in vals(runs, c, d, "crack_top_fraction")]
            cells.append(f"{ms(b)} / {ms(t)}")
        L.append(f"| {name} | " + " | ".join(cells) + " |")
    # The damage before the fracture, % of the free powders, per point.
    if any(vals(runs, c, d, "prefracture_damaged_fraction") for runs in data.values() for c, d in POINTS):
        L += ["", "| chi | Delta | " + " | ".join(f"{n}: damaged before fracture, %" for n in data) + " |",
              "| --- | --- | " + " | ".join("---" for _ in data) + " |"]
        for c, d in POINTS:
            cells = [ms([100.0 * x for x in vals(runs, c, d, "prefracture_damaged_fraction")]) for runs in data.values()]
            L.append(f"| {c:g} | {d:g} | " + " | ".join(cells) + " |")
        cells = [ms([100.0 * x for c, d in POINTS for x in vals(runs, c, d, "prefracture_damaged_fraction")])
                 for runs in data.values()]
        L.append("| all | all | " + " | ".join(cells) + " |")
    # Order at the fracture's start (the packing measures; empty for runs made before them
    # until `crumble analyze RUN` adds them): crystalline fraction / psi_6 global / large holes.
    if any(vals(runs, c, d, "crystalline_fraction") for runs in data.values() for c, d in POINTS):
        L += ["", "| chi | Delta | " + " | ".join(f"{n}: crystalline / psi_6 / large holes" for n in data) + " |",
              "| --- | --- | " + " | ".join("---" for _ in data) + " |"]
        for c, d in POINTS:
            cells = [" / ".join(ms(vals(runs, c, d, k)) for k in
                                ("crystalline_fraction", "psi6_global", "large_hole_fraction")) for runs in data.values()]
            L.append(f"| {c:g} | {d:g} | " + " | ".join(cells) + " |")
    # What each set costs: steps and simulated time of each stage (summary.json stages[]).
    types = []
    for runs in data.values():
        for js in runs.values():
            for j in js:
                for st in j.get("stages", []):
                    if st.get("type") not in types:
                        types.append(st.get("type"))
    if types:
        L += ["", "| set | " + " | ".join(f"{t}: steps / simulated s" for t in types) + " |",
              "| --- | " + " | ".join("---" for _ in types) + " |"]
        for name, runs in data.items():
            cells = []
            for t in types:
                st = [x for js in runs.values() for j in js for x in j.get("stages", []) if x.get("type") == t]
                cells.append(ms([float(x["steps"]) for x in st]) + " / " + ms([float(x["sim_time"]) for x in st]))
            L.append(f"| {name} | " + " | ".join(cells) + " |")
    text = "\n".join(L) + "\n"
    write_text(text, a.out)


if __name__ == "__main__":
    main()
