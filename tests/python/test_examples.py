# examples/python: the sweep script draws Fig. 4 from its runs, the reader script
# reports the numbers of summary.json.
import csv
import json
import os
import subprocess
import sys

import pytest

from conftest import ROOT

pytest.importorskip("crumble")
EX = ROOT / "examples" / "python"


def run(args):
    r = subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, env=os.environ)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_sweep_draws_fig4(tmp_path):
    out = run([EX / "sweep_fig4.py", "--out", tmp_path, "--n", "12", "--chi", "1", "--delta", "0", "1"])
    rows = list(csv.DictReader(open(tmp_path / "sweep.csv")))
    assert [(float(r["chi"]), float(r["delta"])) for r in rows] == [(1, 0), (1, 1)]
    for r in rows:
        s = json.load(open(tmp_path / f"chi1_delta{float(r['delta']):g}" / "summary.json"))
        assert float(r["crack_powders"]) == s["crack_powders"]
        if s["fractal_dimension"] is not None:
            assert float(r["fractal_dimension"]) == s["fractal_dimension"]
    png = (tmp_path / "fig4.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    assert "fig4.png" in out


def test_read_run_reports_the_summary(tiny_run, tmp_path):
    out = run([EX / "read_run.py", tiny_run, "--plot", tmp_path / "c.png"])
    s = json.load(open(tiny_run / "summary.json"))
    d = "none" if s["fractal_dimension"] is None else f"{float(s['fractal_dimension']):.6g}"
    assert f"from arrays:  D_f = {d}, crack powders {s['crack_powders']}" in out
    assert "144 powders" in out
    assert (tmp_path / "c.png").read_bytes()[:4] == b"\x89PNG"
