"""tools/transition_report.py: a synthetic sweep's per-point seed statistics, the runs that
fail along a boundary layer set apart, the verdict words from breakpoints.csv, the figure
and the error on a bad cut."""
import csv
import importlib.util
import os
import subprocess
import sys

import pytest
from conftest import SHAPE_BREAKPOINTS, write_table

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "tools", "transition_report.py")
KEYS = ["chi", "delta", "seed", "run_dir", "status", "fractal_dimension", "free_area_fraction",
        "crack_bottom_fraction", "crack_top_fraction", "psi6_global"]


def load():
    spec = importlib.util.spec_from_file_location("transition_report", SCRIPT)
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def write_sweep(d):
    rows = [  # chi 1, Delta 0: D_f 1.0, 1.2, 1.4; seed 3 fails along the bottom (0.6 > 0.3)
        [1, 0, 1, "a", "done", 1.0, 0.09, 0.0, 0.1, 0.95],
        [1, 0, 2, "b", "done", 1.2, 0.10, 0.1, 0.0, 0.97],
        [1, 0, 3, "c", "done", 1.4, 0.11, 0.6, 0.0, 0.99],
        [1, 3, 1, "e", "done", 1.8, 0.13, 0.0, 0.45, 0.40],  # along the top
        [1, 3, 2, "f", "done", 1.6, 0.15, 0.0, 0.0, 0.50],
        [1, 3, 3, "g", "failed"] + [""] * 5,
    ]
    write_table(os.path.join(d, "sweep.csv"), KEYS, rows)
    with open(os.path.join(d, "breakpoints.csv"), "w") as f:
        f.write(SHAPE_BREAKPOINTS + "1,,,,,2,,,,,,,psi6_global,,,,,\n")


def test_seed_statistics_and_boundary_runs(tmp_path):
    m = load()
    write_sweep(tmp_path)
    rows = m.read_rows(tmp_path / "sweep.csv")
    done = [r for r in rows if r["status"] == "done"]
    st = m.seed_stats(done, "fractal_dimension")
    (d0, mean0, sd0, n0), (d3, mean3, sd3, n3) = st[1.0]
    assert (d0, n0, d3, n3) == (0.0, 3, 3.0, 2)
    assert mean0 == pytest.approx(1.2) and sd0 == pytest.approx(0.2)
    assert mean3 == pytest.approx(1.7) and sd3 == pytest.approx(2 ** 0.5 * 0.1)
    inner = [r for r in done if not m.boundary_failure(r, 0.3)]
    assert [r["run_dir"] for r in inner] == ["a", "b", "f"]
    # A looser cut keeps the run whose crack is 0.45 along the top.
    assert [r["run_dir"] for r in done if not m.boundary_failure(r, 0.5)] == ["a", "b", "e", "f"]


def test_report_verdicts_runs_and_figure(tmp_path):
    write_sweep(tmp_path)
    out = tmp_path / "t"
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    md = (out / "transition.md").read_text()
    assert "4 runs done" not in md and "5 runs done, 3 of them not failing" in md
    assert "| D_f | 1 | 6.2 | 3 | 0.91 | 1.05 ± 0.12 | 1.10 ± 0.10 | sudden (kink) |" in md
    assert "| S_f | 1 | -1.5 | 2 | 0.30 | 0.90 ± 0.40 | 1.05 ± 0.20 | gradual (smooth) |" in md
    assert "| psi_6 global magnitude | 1 | - |" in md and "too few points" in md
    assert "| 1 | 0 | 3 | 1 |" in md and "| 1 | 3 | 2 | 1 |" in md
    assert "Runs not done (failed or not yet run): 1." in md
    png = (out / "transition_measures.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000


def test_bad_cut_and_empty_sweep(tmp_path):
    write_sweep(tmp_path)
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path), "--boundary-cut", "0"], capture_output=True, text=True)
    assert r.returncode == 2 and "--boundary-cut 0.0: must be in (0, 1]" in r.stderr
    (tmp_path / "e").mkdir()
    with open(tmp_path / "e" / "sweep.csv", "w") as f:
        f.write(",".join(KEYS) + "\n1,0,1,a,failed,,,,,\n")
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "e")], capture_output=True, text=True)
    assert r.returncode != 0 and "no finished run" in r.stderr


def test_the_interior_runs_get_their_own_verdict(tmp_path):
    pytest.importorskip("crumble")
    # D_f with a kink at Delta 1 in the runs that stay inside; runs along the bottom layer
    # (crack_bottom_fraction 0.9) carry a smooth rise that the table must not mix in.
    rows = []
    for d in (0.0, 0.5, 1.0, 1.5, 2.0, 3.0):
        for seed, eps in ((1, -0.004), (2, 0.0), (3, 0.004)):
            rows.append([1, d, seed, f"r{d}_{seed}", "done", 1.0 + 0.3 * max(0.0, d - 1.0) + eps, 0.1, 0.0, 0.0, 0.9])
        rows.append([1, d, 9, f"b{d}", "done", 0.5 + 0.1 * d * d, 0.1, 0.9, 0.0, 0.9])
    write_table(tmp_path / "sweep.csv", KEYS, rows)
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path), "--no-figure"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "transition" / "transition.md").read_text()
    part = md.split("do not fail along a boundary layer (18)")[1].split("## Runs per point")[0]
    line = [q for q in part.splitlines() if q.startswith("| D_f | 1 | 18 |")]
    assert line and "sudden (kink)" in line[0], part
    assert abs(float(line[0].split("|")[6].split("±")[0]) - 1.0) < 0.05, line[0]
    assert "| 1 | 0 | 4 | 1 |" in md  # four runs at Delta 0, one along the bottom
