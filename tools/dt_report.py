#!/usr/bin/python3
"""Time-step convergence, reduced-sample part (issue 10; docs/performance.md).

Usage: /usr/bin/python3 tools/dt_report.py SAFETY=DIR [SAFETY=DIR ...] [--ref SAFETY] [--out FILE]

Each DIR holds the runs of one `crumble sweep docs/results/dt_study/safetyNN.toml`
(chi x Delta x seeds, fracture on to strain 0.3 with fracture_progress.csv). For every
point and reading (S_f and six-contact fraction after relaxation; D_f, crack powders and
fragments at the drop end, read as tools/readings_report.py does) the table gives the
mean +- sd over seeds at each safety factor, and how far each mean lies from the
reference's in units of the seed spread: |mean - mean_ref| / sqrt((sd^2 + sd_ref^2) / 2)
(the pooled sd of the two; with 3 seeds a shift below about 1 is within the spread).
"""
import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from readings_report import read_point  # noqa: E402
from screening_report import named_dirs, write_text  # noqa: E402

READINGS = [("free_area_fraction", "S_f", "{:.4f}"), ("six_contact_fraction", "six-contact", "{:.3f}"),
            ("fractal_dimension", "D_f (drop)", "{:.3f}"), ("crack_powders", "crack powders (drop)", "{:.0f}"),
            ("fragments_min_cluster", "fragments (drop)", "{:.1f}")]


def stats(v):
    v = [x for x in v if x is not None and x == x]
    if not v:
        return None, None
    return statistics.mean(v), (statistics.stdev(v) if len(v) > 1 else 0.0)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sets", nargs="+", help="SAFETY=DIR")
    ap.add_argument("--ref", default="0.02", help="reference safety factor (default 0.02)")
    ap.add_argument("--out", help="write the Markdown table here (default: stdout)")
    a = ap.parse_args(argv)
    data = {}
    for k, d in named_dirs(ap, a.sets, "SAFETY"):
        by_end, _, _ = read_point(d)
        data[k] = by_end["drop"]
    if a.ref not in data:
        ap.error(f"--ref {a.ref} is not one of {sorted(data)}")
    safeties = sorted(data, key=float)
    points = sorted(set.intersection(*(set(v) for v in data.values())))
    out = ["| chi | Delta | reading | " + " | ".join(f"safety {s}" for s in safeties) + " | largest shift / pooled sd |",
           "| --- | --- | --- | " + " | ".join("---" for _ in safeties) + " | --- |"]
    worst = {}
    for chi, delta in points:
        for key, name, fmt in READINGS:
            ref_m, ref_s = stats([r[key] for r in data[a.ref][(chi, delta)]])
            cells, shift = [], 0.0
            for s in safeties:
                runs = data[s][(chi, delta)]
                m, sd = stats([r[key] for r in runs])
                cells.append("-" if m is None else f"{fmt.format(m)} +- {fmt.format(sd)} (n={len(runs)})")
                if m is not None and ref_m is not None and s != a.ref:
                    pooled = ((sd * sd + ref_s * ref_s) / 2) ** 0.5
                    shift = max(shift, abs(m - ref_m) / pooled if pooled > 0 else (0.0 if m == ref_m else float("inf")))
            worst[name] = max(worst.get(name, 0.0), shift)
            out.append(f"| {chi:g} | {delta:g} | {name} | " + " | ".join(cells) + f" | {shift:.2f} |")
    out.append("")
    out.append("Largest shift of a mean from the reference's, in pooled seed sd, over the points: " +
               ", ".join(f"{n} {w:.2f}" for n, w in worst.items()))
    text = "\n".join(out) + "\n"
    write_text(text, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
