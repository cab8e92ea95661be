#!/usr/bin/python3
"""Scores of the fidelity screening (docs/fidelity.md) against the paper's claims.

Usage: /usr/bin/python3 tools/screening_report.py [RUNS_DIR] [--design DIR] [--out FILE]
       [--save-csv DIR] [--chi 1,5]

RUNS_DIR (default runs/screening) holds cfgN/<run>/summary.json made by
tools/screening.sh from docs/fidelity/screening/cfgN.toml, or cfgN/runs.csv (one row
per run, as --save-csv writes them: the runs' numbers kept small enough to commit,
so that the report can be made again without the runs). For every design point
it prints, as Markdown, the per-(chi, Delta) means and standard deviations over
seeds, the scores of the paper's claims (a)-(f) and, over the 2^(7-4) design,
each factor's main effect on each score (mean at + minus mean at -).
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

CLAIMS = [
    ("S_f(0)", "(a) S_f at Delta = 0 (hexagonal crystal: 0.093)"),
    ("six(0)", "(a) fraction of free powders with >= 6 contacts at Delta = 0"),
    ("D_f(0,1)", "(b) D_f at Delta = 0 and 1 (paper: 1.2-1.6)"),
    ("D_f(3)-D_f(0)", "(c) rise of D_f from Delta = 0 to 3 (paper: towards 2.0)"),
    ("dS(1-3)-dS(0-1)", "(d) slope change of S_f: slope over 1..3 minus slope over 0..1 (paper: > 0, kink <= 1)"),
    ("cracks chi5", "(e) crack powders at chi = 5 (paper: fractures like chi = 1)"),
    ("frag(3)-frag(0)", "(f) fragments (>= 7 powders) at Delta = 3 minus at Delta = 0 (crumbling)"),
]


def read_design(design_dir):
    """{cfg name: {factor letter: +1/-1}, ...} and {cfg: settings} from the cfg files."""
    signs, sets = {}, {}
    for path in sorted(glob.glob(os.path.join(design_dir, "cfg*.toml"))) + [os.path.join(design_dir, "chosen.toml")]:
        if not os.path.isfile(path):
            continue
        name = os.path.splitext(os.path.basename(path))[0]
        text = open(path).read()
        # the signs in a comment line: 7 factors, or 6 in the mu = 0.1 round
        m = re.search(r"^#.*?(?<![A-Za-z])((?:[A-G][+-](?:\s+|$)){6,7})", text, re.M)
        signs[name] = {t[0]: (1 if t[1] == "+" else -1) for t in m.group(1).split()} if m else {}
        sets[name] = re.findall(r'^"([^"]+)"\s*=\s*(.+?)\s*(?:#.*)?$', text, re.M)
    return signs, sets


def named_dirs(ap, items, what):
    """[(NAME, DIR)] from NAME=DIR arguments; an argparse error names a bad one."""
    out = []
    for s in items:
        name, sep, path = s.partition("=")
        if not sep or not path or not os.path.isdir(path):
            ap.error(f"{s}: needs {what}=DIR with an existing DIR")
        out.append((name, path))
    return out


def write_text(text, out):
    """The report to the file `out`, or to stdout for "-" or None."""
    if out in (None, "-"):
        sys.stdout.write(text)
    else:
        with open(out, "w") as f:
            f.write(text)


# What the report reads of each run (and --save-csv keeps).
KEYS = ["fractal_dimension", "free_area_fraction", "six_contact_fraction", "crack_powders",
        "fragments_min_cluster", "largest_fragment_fraction"]


def read_runs(cfg_dir):
    """{(chi, delta): [summary dicts over seeds, in seed order]}."""
    found = []
    for path in glob.glob(os.path.join(cfg_dir, "chi*_delta*_seed*", "summary.json")):
        m = re.search(r"chi([\d.]+)_delta([\d.]+)_seed(\d+)", path)
        with open(path) as f:
            j = json.load(f)
        found.append((float(m.group(1)), float(m.group(2)), int(m.group(3)), j))
    if not found and os.path.isfile(os.path.join(cfg_dir, "runs.csv")):
        with open(os.path.join(cfg_dir, "runs.csv")) as f:
            for row in csv.DictReader(f):
                j = {k: float(row[k]) if row[k] not in ("", "nan") else None for k in KEYS}
                found.append((float(row["chi"]), float(row["delta"]), int(row["seed"]), j))
    out = {}
    for chi, delta, seed, j in sorted(found, key=lambda t: t[:3]):
        j["_seed"] = seed
        out.setdefault((chi, delta), []).append(j)
    return out


def save_csv(runs, path):
    """The runs of one design point as runs.csv (chi, delta, seed, KEYS)."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["chi", "delta", "seed"] + KEYS)
        for (chi, delta), js in sorted(runs.items()):
            for j in js:
                w.writerow([f"{chi:g}", f"{delta:g}", j["_seed"]] +
                           ["" if j.get(k) is None else repr(float(j[k])) for k in KEYS])


def num(j, k):
    v = j.get(k)
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else math.nan


def vals(runs, chi, delta, k):
    return [x for x in (num(j, k) for j in runs.get((chi, delta), [])) if math.isfinite(x)]


def mean(v):
    return statistics.fmean(v) if v else math.nan


def ms(v):
    if not v:
        return "-"
    if len(v) == 1:
        return f"{v[0]:.3g}"
    m = statistics.fmean(v)
    if abs(m) < 1e-12 * max(abs(x) for x in v):  # a mean of 0 in exact arithmetic, not -7e-17
        m = 0.0
    return f"{m:.3g} ± {statistics.stdev(v):.2g}"


def scores(runs, chis):
    """Claim scores pooled over chis (and seeds); each a (mean, list of per-seed values)."""
    def pooled(delta, k, cs=chis):
        return [x for c in cs for x in vals(runs, c, delta, k)]
    s = {}
    s["S_f(0)"] = pooled(0.0, "free_area_fraction")
    s["six(0)"] = pooled(0.0, "six_contact_fraction")
    s["D_f(0,1)"] = pooled(0.0, "fractal_dimension") + pooled(1.0, "fractal_dimension")
    d = []
    for c in chis:
        a, b = vals(runs, c, 0.0, "fractal_dimension"), vals(runs, c, 3.0, "fractal_dimension")
        if a and b:
            d.append(mean(b) - mean(a))
    s["D_f(3)-D_f(0)"] = d
    k = []
    for c in chis:
        s0, s1, s3 = (mean(vals(runs, c, x, "free_area_fraction")) for x in (0.0, 1.0, 3.0))
        if all(math.isfinite(v) for v in (s0, s1, s3)):
            k.append((s3 - s1) / 2.0 - (s1 - s0))
    s["dS(1-3)-dS(0-1)"] = k
    s["cracks chi5"] = [x for x in vals(runs, 5.0, 0.0, "crack_powders") + vals(runs, 5.0, 1.0, "crack_powders")
                        + vals(runs, 5.0, 3.0, "crack_powders")]
    f = []
    for c in chis:
        a, b = vals(runs, c, 0.0, "fragments_min_cluster"), vals(runs, c, 3.0, "fragments_min_cluster")
        if a and b:
            f.append(mean(b) - mean(a))
    s["frag(3)-frag(0)"] = f
    return s


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("runs_dir", nargs="?", default="runs/screening")
    ap.add_argument("--design", default="docs/fidelity/screening")
    ap.add_argument("--out", default="-")
    ap.add_argument("--save-csv", metavar="DIR", help="also write DIR/cfgN/runs.csv, one row per run")
    ap.add_argument("--chi", help="only these chi values, comma-separated (e.g. 1,5 while chi = 3 is still running)")
    a = ap.parse_args(argv)
    only = {float(c) for c in a.chi.split(",")} if a.chi else None
    signs, sets = read_design(a.design)
    lines = []
    all_scores = {}
    for cfg in sorted(signs, key=lambda n: int(n[3:]) if n[3:].isdigit() else 99):
        runs = read_runs(os.path.join(a.runs_dir, cfg))
        if only is not None:
            runs = {k: v for k, v in runs.items() if k[0] in only}
        if not runs:
            continue
        if a.save_csv:
            save_csv(runs, os.path.join(a.save_csv, cfg, "runs.csv"))
        chis = sorted({c for c, _ in runs})
        seeds = sorted({len(v) for v in runs.values()})
        lines.append(f"### {cfg}: " + " ".join(f"{f}{'+' if s > 0 else '-'}" for f, s in sorted(signs[cfg].items())))
        lines.append("")
        lines.append("settings: " + ", ".join(f"`{k} = {v.strip()}`" for k, v in sets[cfg]))
        lines.append(f"; seeds per point: {seeds}")
        lines.append("")
        lines.append("| chi | Delta | D_f | S_f | >= 6 contacts | crack powders | fragments >= 7 | largest piece |")
        lines.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
        for (c, d) in sorted(runs):
            r = lambda k: ms(vals(runs, c, d, k))
            lines.append(f"| {c:g} | {d:g} | {r('fractal_dimension')} | {r('free_area_fraction')} | "
                         f"{r('six_contact_fraction')} | {r('crack_powders')} | {r('fragments_min_cluster')} | "
                         f"{r('largest_fragment_fraction')} |")
        lines.append("")
        all_scores[cfg] = scores(runs, chis)
    # Scores table and main effects.
    lines.append("### Claims scored per design point (mean ± sd over what each pools)")
    lines.append("")
    lines.append("| point | " + " | ".join(c for c, _ in CLAIMS) + " |")
    lines.append("| --- | " + " | ".join("---" for _ in CLAIMS) + " |")
    for cfg, sc in all_scores.items():
        lines.append(f"| {cfg} | " + " | ".join(ms(sc[c]) for c, _ in CLAIMS) + " |")
    lines.append("")
    lines.append("### Main effects (mean over the points at + minus at -; each aliased with two-factor interactions)")
    lines.append("")
    lines.append("| factor | " + " | ".join(c for c, _ in CLAIMS) + " |")
    lines.append("| --- | " + " | ".join("---" for _ in CLAIMS) + " |")
    for f in "ABCDEFG":
        if not any(f in signs[k] for k in signs):
            continue  # not a factor of this design (F, mu, in the second round)
        row = []
        for c, _ in CLAIMS:
            design = [k for k in all_scores if k.startswith("cfg")]  # the confirmation point is not in the design
            plus = [mean(all_scores[k][c]) for k in design if signs[k].get(f) == 1 and all_scores[k][c]]
            minus = [mean(all_scores[k][c]) for k in design if signs[k].get(f) == -1 and all_scores[k][c]]
            row.append(f"{mean(plus) - mean(minus):+.3g}" if plus and minus else "-")
        lines.append(f"| {f} | " + " | ".join(row) + " |")
    lines.append("")
    lines.append("Claims: " + "; ".join(f"**{c}** {t}" for c, t in CLAIMS) + ".")
    text = "\n".join(lines) + "\n"
    write_text(text, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
