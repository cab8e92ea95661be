"""tools/sweep_report.py: the per-point means and sample sds of a synthetic sweep, the
fracture end (the earlier of drop and saturation, or the limit), and Delta_g rows."""
import csv
import os
import subprocess
import sys

from conftest import SHAPE_BREAKPOINTS, write_table

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "tools", "sweep_report.py")
KEYS = ["chi", "delta", "seed", "run_dir", "status", "fractal_dimension", "free_area_fraction",
        "six_contact_fraction", "crack_powders", "fragments_min_cluster", "largest_fragment_fraction",
        "fractured_at_strain", "saturated_at_strain"]


def write_sweep(d):
    rows = [  # chi 1, Delta 0: D_f 1.0, 1.2, 1.4 (mean 1.2, sd 0.2); one failed run
        [1, 0, 1, "a", "done", 1.0, 0.09, 0.8, 100, 1, 0.9, "", 0.12],
        [1, 0, 2, "b", "done", 1.2, 0.10, 0.7, 200, 2, 0.8, 0.10, 0.14],
        [1, 0, 3, "c", "done", 1.4, 0.11, 0.6, 300, 3, 0.7, "", ""],
        [1, 0, 4, "d", "failed"] + [""] * 8,
        [1, 3, 1, "e", "done", 1.8, 0.13, 0.1, 900, 5, 0.5, "", 0.2],
    ]
    write_table(os.path.join(d, "sweep.csv"), KEYS, rows)
    with open(os.path.join(d, "breakpoints.csv"), "w") as f:
        f.write("chi,delta_g,slope_left,slope_right,rms,points,y_break,delta_g_boot_mean,delta_g_boot_sd,"
                "delta_g_p16,delta_g_p84,boot_samples\n")
        f.write("1,0.98,0.0001,0.009,0.001,10,0.1,1.05,0.2,0.8,1.3,1000\n2,,,,,3,,,,,,\n")


def write_shape_breakpoints(d):
    """breakpoints.csv with the measure columns: S_f's row and D_f's (sudden or gradual)."""
    with open(os.path.join(d, "breakpoints.csv"), "w") as f:
        f.write(SHAPE_BREAKPOINTS)


def test_means_sds_end_and_breakpoints(tmp_path):
    write_sweep(tmp_path)
    out = subprocess.run([sys.executable, SCRIPT, str(tmp_path)], capture_output=True, text=True, check=True).stdout
    lines = out.splitlines()
    row0 = next(l for l in lines if l.startswith("| 1 | 0 |"))
    cells = [c.strip() for c in row0.strip("|").split("|")]
    assert cells[2] == "3"                     # the failed run is not a seed
    assert cells[3] == "1.20 ± 0.20"           # D_f
    assert cells[4] == "0.100 ± 0.010"         # S_f
    assert cells[6] == "200 ± 100"             # crack powders
    # ends: 0.12 (saturation), 0.10 (drop before saturation), none (the limit)
    assert cells[9] == "0.110 ± 0.014 (1 at the limit)"
    row3 = next(l for l in lines if l.startswith("| 1 | 3 |"))
    assert "| 1 | 1.80 |" in row3 and row3.endswith("| 0.200 |")  # one seed: no sd
    assert "| 1 | 0.98 | 1.05 ± 0.20 | 0.80-1.30 | 0.0001 / 0.0090 |" in out
    assert "| 2 | - (too few Delta values) |" in out


def test_sudden_or_gradual_rows(tmp_path):
    write_sweep(tmp_path)
    write_shape_breakpoints(tmp_path)
    out = subprocess.run([sys.executable, SCRIPT, str(tmp_path)], capture_output=True, text=True, check=True).stdout
    # the Delta_g table keeps S_f's row only; the shape table has both measures
    assert out.count("| 1 | 0.98 | 1.05 ± 0.20 |") == 1
    assert "| 1 | 1.10 |" not in out
    assert "| fractal_dimension | 1 | 6.2 | 3 | 0.91 | 1.05 ± 0.12 |" in out
    assert "| free_area_fraction | 1 | -1.5 | 2 | 0.30 | 0.90 ± 0.40 |" in out


def test_no_finished_run_is_an_error(tmp_path):
    with open(tmp_path / "sweep.csv", "w") as f:
        f.write(",".join(KEYS) + "\n1,0,1,a,failed" + "," * 8 + "\n")
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path)], capture_output=True, text=True)
    assert r.returncode != 0 and "no finished run" in r.stderr
