#!/usr/bin/python3
"""Readings 5 (mu) and 6 (when fracture ends) of the fidelity study (docs/fidelity.md).

Usage: /usr/bin/python3 tools/readings_report.py [RUNS_DIR] [--out FILE] [--figure PNG]

RUNS_DIR (default runs/readings) holds muNN/<run>/ made by `crumble sweep
docs/fidelity/readings/muNN.toml`: the chosen readings with mu = 0.1, 0.3, 0.5, the
fracture run on to strain 0.3 (stage.fracture.end = "strain") and analysed every 0.01
of strain (fracture_progress.csv). Each fracture end is read from the same runs:
  drop   the first row at or after the strain where the shear-drop criterion held
         (what stage.fracture.end = "drop" stops at, to within 0.01 of strain); a run
         where it never held ends at 0.3, as the drop ending does
  sat    the first row where the crack powders grew by at most 2% over the last 0.04
         of strain (a saturation end, for samples whose shear force never drops: the
         200 x 200 runs); the last row if that never happens
  either the earlier of drop and sat (stage.fracture.end = "drop_or_saturation")
  0.05, 0.1, 0.2, 0.3   the row at that strain
The paper's claims are scored as in tools/screening_report.py (same functions).
"""
import argparse
import csv
import glob
import json
import math
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from screening_report import CLAIMS, ms, scores, vals as point_vals, write_text  # noqa: E402

ENDS = ["drop", "sat", "either", "0.05", "0.1", "0.2", "0.3"]
SAT_WINDOW, SAT_GROWTH = 0.04, 0.02


def read_progress(run_dir):
    with open(os.path.join(run_dir, "fracture_progress.csv")) as f:
        return list(csv.DictReader(f))


def row_at(rows, end, window=SAT_WINDOW, growth=SAT_GROWTH):
    if end == "drop":
        for r in rows:
            if r["fractured"] == "1":
                return r
        return rows[-1]
    if end == "either":
        return min(row_at(rows, "drop"), row_at(rows, "sat", window, growth), key=lambda r: float(r["strain"]))
    if end == "sat":
        for i, r in enumerate(rows):
            s = float(r["strain"])
            before = [x for x in rows[:i] if float(x["strain"]) <= s - window + 1e-4]  # rows sit a hair below their nominal strain
            c1 = float(r["crack_powders"])
            if before and c1 > 0 and c1 - float(before[-1]["crack_powders"]) <= growth * c1:
                return r
        return rows[-1]
    s = float(end)
    return min(rows, key=lambda r: abs(float(r["strain"]) - s))


def fnum(x):
    try:
        v = float(x)
        return v if math.isfinite(v) else math.nan
    except (TypeError, ValueError):
        return math.nan


def read_point(point_dir):
    """{end: {(chi, delta): [summary-like dicts over seeds]}}, {(chi, delta): [summaries]},
    {(chi, delta): [progress rows per seed]}."""
    by_end = {e: {} for e in ENDS}
    summaries, progress = {}, {}
    for path in sorted(glob.glob(os.path.join(point_dir, "chi*_delta*_seed*", "summary.json"))):
        m = re.search(r"chi([\d.]+)_delta([\d.]+)_seed(\d+)", path)
        key = (float(m.group(1)), float(m.group(2)))
        run = os.path.dirname(path)
        with open(path) as f:
            j = json.load(f)
        rows = read_progress(run)
        summaries.setdefault(key, []).append(j)
        progress.setdefault(key, []).append(rows)
        for e in ENDS:
            r = row_at(rows, e)
            v = {k: j.get(k) for k in ("free_area_fraction", "six_contact_fraction", "mean_coordination")}
            v["fractal_dimension"] = fnum(r["fractal_dimension"])
            v["crack_powders"] = fnum(r["crack_powders"])
            v["fragments_min_cluster"] = fnum(r["fragments_min_cluster"])
            v["largest_fragment_fraction"] = fnum(r["largest_fragment_fraction"])
            v["strain"] = fnum(r["strain"])
            by_end[e].setdefault(key, []).append(v)
    return by_end, summaries, progress


def vals(runs, key, k):
    return point_vals(runs, key[0], key[1], k)


def claims_row(label, runs):
    chis = sorted({c for c, _ in runs})
    sc = scores(runs, chis)
    return f"| {label} | " + " | ".join(ms(sc[c]) for c, _ in CLAIMS) + " |"


def figure(progress, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    chis = sorted({c for c, _ in progress})
    deltas = sorted({d for _, d in progress})
    fig, axes = plt.subplots(2, len(chis), figsize=(4 * len(chis), 6.5), sharex=True, squeeze=False)
    for col, c in enumerate(chis):
        for d in deltas:
            runs = progress.get((c, d), [])
            if not runs:
                continue
            n = min(len(r) for r in runs)
            s = [float(runs[0][i]["strain"]) for i in range(n)]
            for row, key in enumerate(("fractal_dimension", "crack_powders")):
                # D_f of fewer than 20 crack powders says nothing (a few boxes): left out.
                ys = [[fnum(r[i][key]) if key != "fractal_dimension" or fnum(r[i]["crack_powders"]) >= 20
                       else math.nan for r in runs] for i in range(n)]
                m = [statistics.fmean([y for y in v if math.isfinite(y)]) if any(math.isfinite(y) for y in v)
                     else math.nan for v in ys]
                sd = [statistics.stdev([y for y in v if math.isfinite(y)]) if sum(math.isfinite(y) for y in v) > 1
                      else 0.0 for v in ys]
                ax = axes[row][col]
                line, = ax.plot(s, m, label=f"Delta = {d:g}")
                ax.fill_between(s, [a - b for a, b in zip(m, sd)], [a + b for a, b in zip(m, sd)],
                                color=line.get_color(), alpha=0.15)
        axes[0][col].set_title(f"chi = {c:g}")
        axes[0][col].set_ylabel("D_f (of >= 20 crack powders)")
        axes[0][col].set_ylim(0.8, 2.1)
        axes[1][col].set_ylabel("crack powders")
        axes[1][col].set_xlabel("shear strain")
        axes[0][col].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("runs_dir", nargs="?", default="runs/readings")
    ap.add_argument("--out", default="-")
    ap.add_argument("--figure", default="")
    a = ap.parse_args(argv)
    points = sorted(d for d in glob.glob(os.path.join(a.runs_dir, "mu*")) if os.path.isdir(d))
    data = {os.path.basename(p): read_point(p) for p in points}
    data = {k: v for k, v in data.items() if v[1]}
    L = []
    head = "| | " + " | ".join(c for c, _ in CLAIMS) + " |"
    sep = "| --- | " + " | ".join("---" for _ in CLAIMS) + " |"
    L += ["### Reading 6: the claims scored at each fracture end (mu = 0.5)", ""]
    if "mu05" in data:
        by_end, summ, prog = data["mu05"]
        L += [head.replace("| |", "| end |", 1), sep]
        for e in ENDS:
            L.append(claims_row(e, by_end[e]))
        L += ["", "Per point at the drop end and at strain 0.3 (mean ± sd over seeds):", "",
              "| chi | Delta | drop held (runs) | strain at drop | peak strain | D_f drop | D_f 0.3 | crack powders drop | crack powders 0.3 | fragments >= 7 drop | fragments >= 7 0.3 |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for key in sorted(summ):
            c, d = key
            fr = vals(summ, key, "fractured_at_strain")
            pk = vals(summ, key, "peak_shear_strain")
            L.append(f"| {c:g} | {d:g} | {len(fr)} of {len(summ[key])} | {ms(fr)} | {ms(pk)} | "
                     f"{ms(vals(by_end['drop'], key, 'fractal_dimension'))} | {ms(vals(by_end['0.3'], key, 'fractal_dimension'))} | "
                     f"{ms(vals(by_end['drop'], key, 'crack_powders'))} | {ms(vals(by_end['0.3'], key, 'crack_powders'))} | "
                     f"{ms(vals(by_end['drop'], key, 'fragments_min_cluster'))} | {ms(vals(by_end['0.3'], key, 'fragments_min_cluster'))} |")
        L.append("")
        if a.figure:
            figure(prog, a.figure, "D_f and crack powders against strain (mu = 0.5; mean ± sd over seeds)")
            L += [f"Figure: `{a.figure}`.", ""]
    L += ["### Reading 5: mu, scored at the drop end, the saturation end and at strain 0.3", "", head.replace("| |", "| mu, end |", 1), sep]
    for name, (by_end, summ, _) in data.items():
        mu = float(name[2:]) / 10.0
        seeds = sorted({len(v) for v in summ.values()})
        for e in ("drop", "sat", "either", "0.3"):
            L.append(claims_row(f"{mu:g}, {e} (seeds {seeds})", by_end[e]))
    for name, (by_end, summ, _) in data.items():
        mu = float(name[2:]) / 10.0
        L += ["", f"mu = {mu:g}, drop end, per point (mean ± sd over seeds):", "",
              "| chi | Delta | D_f | S_f | >= 6 contacts | crack powders | fragments >= 7 | strain at drop |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for key in sorted(summ):
            d = by_end["drop"]
            L.append(f"| {key[0]:g} | {key[1]:g} | {ms(vals(d, key, 'fractal_dimension'))} | "
                     f"{ms(vals(d, key, 'free_area_fraction'))} | {ms(vals(d, key, 'six_contact_fraction'))} | "
                     f"{ms(vals(d, key, 'crack_powders'))} | {ms(vals(d, key, 'fragments_min_cluster'))} | "
                     f"{ms(vals(summ, key, 'fractured_at_strain'))} |")
    # Reading 7: where the cracks are (summary.json at the stage end, strain 0.3; runs
    # made before the key existed get it from `crumble analyze RUN_DIR`).
    L += ["", "### Reading 7: where the cracks are, at strain 0.3", "",
          "Share of the kept crack powders in the lowest tenth of the height (the black layer and "
          "above it), the highest tenth (gray layer and below it) and the middle four tenths "
          "(evenly scattered cracks: 0.1, 0.1, 0.4); mean ± sd over seeds.", "",
          "| chi | Delta | " + " | ".join(f"mu {float(n[2:]) / 10:g}: bottom / top / middle" for n in data) + " |",
          "| --- | --- | " + " | ".join("---" for _ in data) + " |"]
    keys = sorted(set().union(*(set(v[1]) for v in data.values())))
    for key in keys:
        cells = []
        for name, (_, summ, _) in data.items():
            runs = [j for j in summ.get(key, []) if j.get("crack_height_profile")]
            mid = [sum(j["crack_height_profile"][3:7]) for j in runs]
            cells.append(f"{ms([j['crack_bottom_fraction'] for j in runs])} / "
                         f"{ms([j['crack_top_fraction'] for j in runs])} / {ms(mid)}" if runs else "-")
        L.append(f"| {key[0]:g} | {key[1]:g} | " + " | ".join(cells) + " |")
    L += ["", "Claims: " + "; ".join(f"**{c}** {t}" for c, t in CLAIMS) + "."]
    text = "\n".join(L) + "\n"
    write_text(text, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
