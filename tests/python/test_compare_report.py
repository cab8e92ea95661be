"""tools/compare_report.py: claim scores of two synthetic sets of runs side by side, only
the screening's points read, and the error exits."""
import json
import os
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "tools", "compare_report.py")


def make_set(root, df3):
    """chi 1 and 5 x Delta 0, 1, 3, two seeds; D_f 1.0 / 1.2 at Delta 0 and df3 +- 0.1 at 3."""
    for chi in (1, 5):
        for delta in (0, 1, 3, 2):  # Delta 2 is not a screening point: ignored
            for seed in (1, 2):
                d = os.path.join(root, f"chi{chi}_delta{delta}_seed{seed}")
                os.makedirs(d)
                df = {0: 1.0 + 0.2 * (seed - 1), 1: 1.3, 3: df3 + 0.2 * (seed - 1.5), 2: 9.0}[delta]
                j = {"fractal_dimension": df, "free_area_fraction": 0.1, "six_contact_fraction": 0.5,
                     "crack_powders": 100 * chi + seed, "fragments_min_cluster": 1,
                     "crack_bottom_fraction": 0.1 * seed if delta == 3 else 0.5, "crack_top_fraction": 0.0,
                     "prefracture_damaged_fraction": 0.01 * chi * seed,
                     "crystalline_fraction": 0.9 - 0.1 * delta, "psi6_global": 0.8, "large_hole_fraction": 0.01 * seed,
                     "stages": [{"type": "compress", "steps": 1000 * seed, "sim_time": 0.001 * seed},
                                {"type": "fracture", "steps": 500, "sim_time": 0.002}]}
                with open(os.path.join(d, "summary.json"), "w") as f:
                    json.dump(j, f)


def test_two_sets_side_by_side(tmp_path):
    make_set(tmp_path / "a", 1.8)
    make_set(tmp_path / "b", 1.5)
    out = subprocess.run([sys.executable, SCRIPT, f"one={tmp_path / 'a'}", f"two={tmp_path / 'b'}"],
                         capture_output=True, text=True, check=True).stdout
    row = {}
    for l in out.splitlines():  # the claims table (the first rows named so)
        if l.startswith("| one") or l.startswith("| two"):
            row.setdefault(l.split("|")[1].strip(), [c.strip() for c in l.strip("|").split("|")])
    # rise of D_f from Delta 0 (mean 1.1) to 3 (mean df3), the same for both chi: no spread
    assert row["one"][5].startswith("0.7")
    assert row["two"][5].startswith("0.4")
    assert row["one"][6].startswith("0 ")  # S_f flat: no slope change
    assert row["one"][7] == "502 ± 0.55"  # chi 5 cracks: 501, 502 at three Delta values (mean 501.5)
    assert "| 1 | 3 | 1.8 ± 0.14 / 0.1 ± 0 / 0.5 ± 0 / " in out  # per point: chi 1, Delta 3 of set one
    assert "9" not in row["one"][3]  # Delta 2 never read
    # where the cracks are: Delta 3 pools 0.1 and 0.2 over chi 1 and 5 (mean 0.15)
    assert "| one | 0.5 ± 0 / 0 ± 0 | 0.5 ± 0 / 0 ± 0 | 0.15 ± 0.058 / 0 ± 0 |" in out
    # damaged before the fracture: chi 5 gives 5 % and 10 % for seeds 1 and 2
    assert "| 5 | 3 | 7.5 ± 3.5 | 7.5 ± 3.5 |" in out
    # order at the fracture's start: chi 1, Delta 1: crystalline 0.8, psi_6 0.8, holes 0.01 and 0.02
    assert "| 1 | 1 | 0.8 ± 0 / 0.8 ± 0 / 0.015 ± 0.0071 | 0.8 ± 0 / 0.8 ± 0 / 0.015 ± 0.0071 |" in out
    # stage costs over the 12 runs read (seeds 1 and 2 alternate): compress 1500 +- 522 steps
    cost = [l for l in out.splitlines() if l.startswith("| set | compress")]
    assert cost == ["| set | compress: steps / simulated s | fracture: steps / simulated s |"]
    assert "| one | 1.5e+03 ± 5.2e+02 / 0.0015 ± 0.00052 | 500 ± 0 / 0.002 ± 0 |" in out


def test_bad_argument_is_an_error(tmp_path):
    r = subprocess.run([sys.executable, SCRIPT, f"x={tmp_path / 'missing'}"], capture_output=True, text=True)
    assert r.returncode != 0 and "needs NAME=DIR" in r.stderr
    os.makedirs(tmp_path / "empty")
    r = subprocess.run([sys.executable, SCRIPT, f"x={tmp_path / 'empty'}"], capture_output=True, text=True)
    assert r.returncode != 0 and "no runs" in r.stderr
