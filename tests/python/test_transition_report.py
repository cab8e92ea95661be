"""tools/transition_report.py: a synthetic sweep's per-point seed statistics, the runs that
fail along a boundary layer set apart, the verdict words from breakpoints.csv, the figure
and the error on a bad cut."""
import csv
import importlib.util
import os
import subprocess
import sys

import pytest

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
    with open(os.path.join(d, "sweep.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(KEYS)
        w.writerows(rows)
    with open(os.path.join(d, "breakpoints.csv"), "w") as f:
        f.write("chi,delta_g,slope_left,slope_right,rms,points,y_break,delta_g_boot_mean,delta_g_boot_sd,"
                "delta_g_p16,delta_g_p84,boot_samples,measure,delta_aicc,smooth_degree,kink_share,kink_breakpoint,"
                "kink_breakpoint_sd\n")
        f.write("1,0.98,0.0001,0.009,0.001,10,0.1,1.05,0.2,0.8,1.3,1000,free_area_fraction,-1.5,2,0.3,0.9,0.4\n")
        f.write("1,1.1,0.01,0.3,0.05,10,1.2,1.1,0.1,1,1.25,1000,fractal_dimension,6.25,3,0.91,1.05,0.12\n")
        f.write("1,,,,,2,,,,,,,psi6_global,,,,,\n")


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
