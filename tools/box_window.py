#!/usr/bin/python3
"""D_f of finished runs read through another box-counting window, beside the default one.

Usage: /usr/bin/python3 tools/box_window.py RUN_DIR... [--exe crumble] [--scratch DIR]
       [--min-size 0.125] [--min-occupancy 0] [--out FILE]

For each run directory with checkpoint_end_fracture.bin: copies config.toml,
summary.json, log.txt and that checkpoint to SCRATCH/NAME (the run itself is not
touched), runs `crumble analyze` there with analysis.box_min_size = MIN_SIZE (mean
diameters) and analysis.box_min_occupancy = MIN_OCCUPANCY, and reads both D_f. The
default reading (boxes from one diameter, fitted where occupied boxes hold >= 8 crack
powders) is the scaling range of the crack set; MIN_SIZE 0.125 and MIN_OCCUPANCY 0 count
boxes down to an eighth of a diameter and fit every size, as a box count of a crack map
drawn with 8 pixels per diameter would. Prints one row per run, then the mean ± sample
standard deviation per (chi, Delta). Markdown on stdout or FILE.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from screening_report import write_text  # noqa: E402

FILES = ("config.toml", "summary.json", "log.txt", "checkpoint_end_fracture.bin")


def reanalyze(run, scratch, exe, min_size, min_occupancy):
    """Both readings of one run: (parameters, default D_f, other D_f, its window, crack powders)."""
    with open(os.path.join(run, "summary.json")) as f:
        base = json.load(f)
    name = os.path.basename(os.path.normpath(run))
    dst = os.path.join(scratch, name)
    os.makedirs(dst, exist_ok=True)
    for fn in FILES:
        if os.path.exists(os.path.join(run, fn)):
            shutil.copy2(os.path.join(run, fn), os.path.join(dst, fn))
    cmd = [exe, "analyze", dst, "--set", f"analysis.box_min_size={min_size}",
           "--set", f"analysis.box_min_occupancy={min_occupancy}"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    with open(os.path.join(dst, "summary.json")) as f:
        other = json.load(f)
    if other.get("crack_powders") != base.get("crack_powders"):
        sys.exit(f"{run}: the reanalysis found {other.get('crack_powders')} crack powders, "
                 f"summary.json {base.get('crack_powders')} (another build's analysis?)")
    return base["parameters"], base.get("fractal_dimension"), other.get("fractal_dimension"), \
        other.get("fractal_fit_window", {}), base.get("crack_powders")


def ms(v):
    v = [x for x in v if x is not None]
    if not v:
        return "-"
    if len(v) == 1:
        return f"{v[0]:.2f}"
    return f"{statistics.mean(v):.2f} ± {statistics.stdev(v):.2f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--exe", default="crumble")
    ap.add_argument("--scratch", default="runs/box_window")
    ap.add_argument("--min-size", type=float, default=0.125)
    ap.add_argument("--min-occupancy", type=float, default=0.0)
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    rows = []
    for run in a.runs:
        if not os.path.exists(os.path.join(run, "checkpoint_end_fracture.bin")):
            print(f"skipped {run}: no checkpoint_end_fracture.bin", file=sys.stderr)
            continue
        rows.append((run,) + reanalyze(run, a.scratch, a.exe, a.min_size, a.min_occupancy))
    if not rows:
        sys.exit("no run with checkpoint_end_fracture.bin")
    L = [f"Box window: default (from 1 diameter, occupancy >= 8) against from {a.min_size:g} "
         f"diameters, occupancy >= {a.min_occupancy:g}.", "",
         "| run | chi | Delta | seed | crack powders | D_f default | D_f other | other's fit [mm] |",
         "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    points = {}
    for run, par, d0, d1, win, n in rows:
        key = (par["contact.chi"], par["sample.delta"])
        points.setdefault(key, []).append((d0, d1))
        fit = f"{win.get('min_size', 0) * 1e3:.3g}-{win.get('max_size', 0) * 1e3:.3g}" if win else "-"
        f0 = "-" if d0 is None else f"{d0:.3f}"
        f1 = "-" if d1 is None else f"{d1:.3f}"
        L.append(f"| {os.path.basename(os.path.normpath(run))} | {key[0]:g} | {key[1]:g} | "
                 f"{par['sample.seed']} | {n} | {f0} | {f1} | {fit} |")
    L += ["", "| chi | Delta | runs | D_f default | D_f other | other - default |", "| --- | --- | --- | --- | --- | --- |"]
    for (chi, delta), v in sorted(points.items()):
        diff = [b - c for c, b in v if b is not None and c is not None]
        L.append(f"| {chi:g} | {delta:g} | {len(v)} | {ms([x for x, _ in v])} | {ms([y for _, y in v])} | {ms(diff)} |")
    write_text("\n".join(L) + "\n", a.out)


if __name__ == "__main__":
    main()
