"""tools/screening_report.py on a made-up two-point design: a main effect equals the
difference the numbers were made with, and the report made again from --save-csv's
runs.csv (without the runs) is the same text."""
import json
import os
import subprocess
import sys

from conftest import ROOT

SCRIPT = os.path.join(ROOT, "tools", "screening_report.py")
POINTS = {"cfg1": ("A- B- C- D+ E+ G+", 1.0, 1.5), "cfg2": ("A+ B- C- D- E- G+", 1.2, 1.4)}


def make(tmp_path):
    design, runs = tmp_path / "design", tmp_path / "runs"
    design.mkdir()
    for cfg, (signs, d0, d3) in POINTS.items():
        (design / f"{cfg}.toml").write_text(f"# point\n# {signs}\n[set]\n\"material.mu\" = 0.1\n")
        for chi in (1, 5):
            for delta, d_f in ((0, d0), (1, 0.5 * (d0 + d3)), (3, d3)):
                for seed in (1, 2):
                    run = runs / cfg / f"chi{chi}_delta{delta}_seed{seed}"
                    run.mkdir(parents=True)
                    (run / "summary.json").write_text(json.dumps({
                        "fractal_dimension": d_f + 0.01 * (seed - 1.5), "free_area_fraction": 0.1 + 0.01 * delta,
                        "six_contact_fraction": 0.5, "crack_powders": 100 * chi + seed,
                        "fragments_min_cluster": 2, "largest_fragment_fraction": 0.9}))
    return design, runs


def report(*args):
    r = subprocess.run([sys.executable, SCRIPT, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_main_effect_and_csv_round_trip(tmp_path):
    design, runs = make(tmp_path)
    text = report(runs, "--design", design, "--save-csv", tmp_path / "kept")
    row = next(l for l in text.splitlines() if l.startswith("| A |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert float(cells[4]) == -0.3  # rise of D_f: 0.2 at A+ against 0.5 at A-
    assert "; seeds per point: [2]" in text
    assert (tmp_path / "kept" / "cfg2" / "runs.csv").read_text().count("\n") == 1 + 2 * 3 * 2
    assert report(tmp_path / "kept", "--design", design) == text


def test_chi_filter_keeps_only_those_points(tmp_path):
    design, runs = make(tmp_path)
    text = report(runs, "--design", design, "--chi", "5")
    rows = [l for l in text.splitlines() if l.startswith("| 5 | ") or l.startswith("| 1 | ")]
    assert rows and all(l.startswith("| 5 | ") for l in rows)
