"""tools/window_report.py: the saturation end for two windows on synthetic progress rows
whose crack count grows, pauses for 0.05 of strain, grows again and then stops."""
import csv
import os
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "tools", "window_report.py")
FIELDS = ["step", "strain", "crack_powders", "fractal_dimension", "fragments_min_cluster",
          "largest_fragment_fraction", "fractured"]


def counts(k):
    """Crack powders at strain 0.01 k: +100 per row to 0.10, flat to 0.15, +100 per row
    to 0.20, flat after."""
    if k <= 10:
        return 100 * k
    if k <= 15:
        return 1000
    if k <= 20:
        return 1000 + 100 * (k - 15)
    return 1500


def make_run(d, fractured_from=None, shares=False):
    """shares: the crack_bottom_fraction / crack_top_fraction columns of newer builds
    (0.01 k and 0.5; empty where there are no crack powders, as a run writes them)."""
    os.makedirs(d)
    with open(os.path.join(d, "fracture_progress.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS + (["crack_bottom_fraction", "crack_top_fraction"] if shares else []))
        w.writeheader()
        for k in range(31):  # rows a hair below their nominal strain, as a run writes them
            row = {"step": 1000 * k, "strain": f"{0.01 * k - 1e-6:.7f}" if k else "0",
                   "crack_powders": counts(k), "fractal_dimension": 1.0 + 0.02 * k,
                   "fragments_min_cluster": 1 + k // 10, "largest_fragment_fraction": 1.0 - 0.01 * k,
                   "fractured": int(fractured_from is not None and k >= fractured_from)}
            if shares:
                row["crack_bottom_fraction"] = f"{0.01 * k:g}" if counts(k) else ""
                row["crack_top_fraction"] = "0.5" if counts(k) else ""
            w.writerow(row)


def table(out):
    return {(c[0], c[1]): c[2:] for c in ([x.strip() for x in l.strip("|").split("|")] for l in out.splitlines()[2:])}


def test_windows(tmp_path):
    make_run(tmp_path / "a")
    make_run(tmp_path / "b", fractured_from=12)
    out = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "a"), str(tmp_path / "b")],
                         capture_output=True, text=True, check=True).stdout
    t = table(out)
    # 0.04: the pause holds from 0.14 (1000 at 0.10 and at 0.14); 0.08 needs 1500 flat from 0.20 to 0.28
    assert t[("a", "saturation, window 0.04")] == ["0.14", "1000", "1.280", "2", "0.860", "- / -"]  # no share columns
    assert t[("a", "saturation, window 0.08")][0] == "0.28"
    assert t[("a", "strain limit")][0] == "0.30 (limit)"
    # the drop held from 0.12: drop-or-saturation stops there for both windows
    assert t[("b", "drop or saturation, window 0.04")][0] == "0.12"
    assert t[("b", "drop or saturation, window 0.08")][0] == "0.12"
    assert t[("a", "drop or saturation, window 0.08")][0] == "0.28"
    # with the share columns: the row's shares
    make_run(tmp_path / "c", shares=True)
    out = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "c")], capture_output=True, text=True, check=True).stdout
    assert table(out)[("c", "saturation, window 0.04")][-1] == "0.14 / 0.50"
    assert table(out)[("c", "strain limit")][-1] == "0.30 / 0.50"
    # a window longer than the run never holds: the last row, marked
    out = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "a"), "--windows", "0.5"],
                         capture_output=True, text=True, check=True).stdout
    assert table(out)[("a", "saturation, window 0.5")][0] == "0.30 (limit)"


def test_errors(tmp_path):
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path)], capture_output=True, text=True)
    assert r.returncode != 0 and "no fracture_progress.csv" in r.stderr
    make_run(tmp_path / "a")
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "a"), "--windows", "0.04,x"], capture_output=True,
                       text=True)
    assert r.returncode != 0 and "--windows" in r.stderr
