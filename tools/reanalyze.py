#!/usr/bin/python3
"""Finished runs reanalyzed with other analysis.* settings, beside their own analysis.

Usage: /usr/bin/python3 tools/reanalyze.py RUN_DIR... --set KEY=VALUE [--set ...]
       [--exe crumble] [--scratch DIR] [--name NAME] [--out FILE]

For each run directory with checkpoint_end_fracture.bin: copies config.toml,
summary.json, log.txt and its checkpoint_end_*.bin to SCRATCH/NAME/RUN (the run itself
is not touched), runs `crumble analyze` there with the --set values, and prints one row
per run (its own reading, then the other) and the mean ± sample standard deviation per
(chi, Delta), as Markdown on stdout or FILE. For example the crack powders counted
against the contacts of the end of compression instead of the start of fracture:
  tools/reanalyze.py runs/sweep_reduced/chi* --set analysis.crack_reference=relax
(tools/box_window.py does the same for the box-counting window, several at once.)
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from screening_report import write_text  # noqa: E402
from sweep_report import ms  # noqa: E402

# (summary.json key, column head, format)
COLUMNS = [("crack_powders", "crack powders", "{:.0f}"), ("fractal_dimension", "D_f", "{:.2f}"),
           ("fragments_min_cluster", "fragments >= 7", "{:.0f}"),
           ("largest_fragment_fraction", "largest piece", "{:.2f}"),
           ("crack_bottom_fraction", "lowest tenth", "{:.2f}")]


def reanalyze(run, dst, exe, sets, checkpoints="checkpoint_end_*.bin"):
    """summary.json of the run and of its copy in dst (config, summary, log and the
    checkpoints matching the glob `checkpoints`) reanalyzed with `sets`."""
    with open(os.path.join(run, "summary.json")) as f:
        base = json.load(f)
    os.makedirs(dst, exist_ok=True)
    for src in [os.path.join(run, fn) for fn in ("config.toml", "summary.json", "log.txt")] + \
            sorted(glob.glob(os.path.join(run, checkpoints))):
        if os.path.exists(src):
            shutil.copy2(src, os.path.join(dst, os.path.basename(src)))
    cmd = [exe, "analyze", dst] + [x for s in sets for x in ("--set", s)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    with open(os.path.join(dst, "summary.json")) as f:
        return base, json.load(f)


def cell(summary, key, fmt):
    v = summary.get(key)
    return "-" if v is None else fmt.format(v)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--set", dest="sets", action="append", required=True, metavar="KEY=VALUE",
                    help="an analysis.* setting (repeatable)")
    ap.add_argument("--exe", default="crumble")
    ap.add_argument("--scratch", default="runs/reanalyze")
    ap.add_argument("--name", help="subdirectory of SCRATCH (default: from the settings)")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    name = a.name or "_".join(s.split("=", 1)[0].split(".")[-1] + "-" + s.split("=", 1)[-1] for s in a.sets)
    rows = []
    for run in a.runs:
        if not os.path.exists(os.path.join(run, "checkpoint_end_fracture.bin")):
            print(f"skipped {run}: no checkpoint_end_fracture.bin", file=sys.stderr)
            continue
        dst = os.path.join(a.scratch, name, os.path.basename(os.path.normpath(run)))
        rows.append((run,) + reanalyze(run, dst, a.exe, a.sets))
    if not rows:
        sys.exit("no run with checkpoint_end_fracture.bin")
    heads = " | ".join(f"{h} (own) | {h} (other)" for _, h, _ in COLUMNS)
    L = [f"Each run's own analysis (own) and the same fracture reanalyzed with {', '.join(f'`{s}`' for s in a.sets)} "
         "(other).", "", "| run | chi | Delta | seed | " + heads + " |", "| --- " * (4 + 2 * len(COLUMNS)) + "|"]
    points = {}
    for run, base, other in rows:
        par = base["parameters"]
        key = (par["contact.chi"], par["sample.delta"])
        points.setdefault(key, []).append((base, other))
        L.append(f"| {os.path.basename(os.path.normpath(run))} | {key[0]:g} | {key[1]:g} | {par['sample.seed']} | " +
                 " | ".join(f"{cell(base, k, f)} | {cell(other, k, f)}" for k, _, f in COLUMNS) + " |")
    L += ["", "Mean ± sample standard deviation over the runs of each point:", "",
          "| chi | Delta | runs | " + heads + " |", "| --- " * (3 + 2 * len(COLUMNS)) + "|"]
    for (chi, delta), v in sorted(points.items()):
        cols = [ms([s.get(k) for s in side], f) for k, _, f in COLUMNS for side in ([b for b, _ in v], [o for _, o in v])]
        L.append(f"| {chi:g} | {delta:g} | {len(v)} | " + " | ".join(cols) + " |")
    write_text("\n".join(L) + "\n", a.out)


if __name__ == "__main__":
    main()
