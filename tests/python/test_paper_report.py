"""tools/paper_report.py: one row per run at the default fracture end (drop or
saturation, whichever first) read from the progress rows, the relaxation's cycles from
config.toml, and the slabs beside the layers from the stage-end dumps."""
import csv
import json
import math
import os
import subprocess
import sys

from test_density_profile import write_crystal

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "tools", "paper_report.py")
FIELDS = ["step", "strain", "crack_powders", "fractal_dimension", "fragments_min_cluster",
          "largest_fragment_fraction", "fractured", "crack_bottom_fraction", "crack_top_fraction"]


def make_run(d, counts, fractured_from=None, end="strain limit 0.3 reached", dumps=False):
    os.makedirs(os.path.join(d, "snapshots"))
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"free_area_fraction": 0.0951, "six_contact_fraction": 0.25,
                   "parameters": {"sample.delta": 1.4, "sample.seed": 2},
                   "stages": [{"type": "compress"}, {"type": "relax"}, {"type": "fracture", "end": end}]}, f)
    with open(os.path.join(d, "config.toml"), "w") as f:
        f.write('[[stage]]\ntype = "compress"\n[[stage]]\ntype = "relax"\ncycles = 0.5\n'
                '[[stage]]\ntype = "fracture"\n')
    with open(os.path.join(d, "fracture_progress.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS)
        w.writeheader()
        for k, c in enumerate(counts):
            w.writerow({"step": 1000 * k, "strain": f"{0.01 * k - 1e-6:.7f}" if k else "0", "crack_powders": c,
                        "fractal_dimension": 1.0 + 0.01 * k, "fragments_min_cluster": 1 + k,
                        "largest_fragment_fraction": 0.99, "fractured": int(fractured_from is not None and k >= fractured_from),
                        "crack_bottom_fraction": f"{0.1 * k:g}" if c else "", "crack_top_fraction": "0.05" if c else ""})
    if dumps:
        write_crystal(os.path.join(d, "snapshots", "end_compress_000001000.dump"))
        write_crystal(os.path.join(d, "snapshots", "end_relax_000002000.dump"), gap_rows=(3, 4))


def table(out):
    return {c[0]: c[1:] for c in ([x.strip() for x in l.strip("|").split("|")] for l in out.splitlines()[2:])}


def test_rows(tmp_path):
    grow = [0, 100, 200, 300, 300, 300, 300, 300, 350]  # flat from 0.03: saturated at 0.07 (window 0.04)
    make_run(tmp_path / "sat", grow, dumps=True)
    make_run(tmp_path / "drop", grow, fractured_from=2)
    make_run(tmp_path / "lim", [0, 100, 200, 300, 400], end="strain limit 0.04 reached")
    out = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "sat"), str(tmp_path / "drop"), str(tmp_path / "lim")],
                         capture_output=True, text=True, check=True).stdout
    t = table(out)
    assert t["sat"][:10] == ["1.4", "2", "0.5", "0.0951", "0.25", "0.07 (saturated)", "300", "1.070", "8", "0.70 / 0.05"]
    assert t["drop"][5:7] == ["0.02 (drop)", "200"]
    assert t["lim"][5:7] == ["0.04 (limit)", "400"]
    # the crystal (0.907) after compression; rows pulled apart near the bottom after relaxation
    black, gray, bulk = t["sat"][10:13]
    c, r = (float(v) for v in black.split(" -> "))
    assert abs(c - math.pi / (2 * math.sqrt(3))) < 0.01 and r < c - 0.08
    assert gray.split(" -> ")[0] == gray.split(" -> ")[1]
    assert abs(float(bulk) - math.pi / (2 * math.sqrt(3))) < 0.003
    assert t["drop"][10:13] == ["- -> -", "- -> -", "-"]  # no dumps


def test_errors(tmp_path):
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path)], capture_output=True, text=True)
    assert r.returncode != 0 and "not a finished run directory" in r.stderr


def test_means(tmp_path):
    # two seeds of one Delta: saturated at strain 0.07 with 300 crack powders, and at 0.05 with 100
    make_run(tmp_path / "a", [0, 100, 200, 300, 300, 300, 300, 300])
    make_run(tmp_path / "b", [0, 100, 100, 100, 100, 100])
    out = subprocess.run([sys.executable, SCRIPT, "--means", str(tmp_path / "a"), str(tmp_path / "b")],
                         capture_output=True, text=True, check=True).stdout
    assert table(out.split("\n\n")[0])["b"][5:7] == ["0.05 (limit)", "100"]
    means = out.split("mean ± standard deviation")[1]
    row = next(l for l in means.splitlines() if l.startswith("| 1.4 |"))
    c = [x.strip() for x in row.strip("|").split("|")]
    assert c[:4] == ["1.4", "2", "0.0951 ± 0.0000", "0.25 ± 0.00"]
    assert c[4] == "1.06 ± 0.01"  # D_f 1 + 0.01 k at k = 7 and 5
    assert c[5] == "200 ± 141"  # 300 and 100
    assert c[6] == "0.60 ± 0.14"  # bottom shares 0.7 and 0.5
    assert c[7] == "7 ± 1" and c[8] == "0.99 ± 0.00"  # fragments 8 and 6
