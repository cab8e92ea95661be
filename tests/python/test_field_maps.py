"""tools/field_maps.py on a tiny finished run: the per-powder fields give summary.json's
numbers (D2_min over the relaxation and the fracture, the crack powders), the layers carry
no D2_min, the map is a PNG, and a directory without checkpoints is refused."""
import csv
import json
import math
import os
import subprocess
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "tools", "field_maps.py")


def test_fields_match_the_summary_and_the_map_is_drawn(tiny_run, tmp_path):
    out, table = tmp_path / "maps.png", tmp_path / "fields.csv"
    r = subprocess.run([sys.executable, SCRIPT, str(tiny_run), "--out", str(out), "--csv", str(table)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    s = json.loads((tiny_run / "summary.json").read_text())
    rows = list(csv.DictReader(open(table)))
    assert len(rows) == s["particles"] == 144
    assert [int(q["id"]) for q in rows] == list(range(144))
    free = [q for q in rows if q["group"] == "0"]
    assert all(q["d2min_relax"] == "" and q["d2min_fracture"] == "" for q in rows if q["group"] != "0")
    for w in ("relax", "fracture"):
        v = [float(q["d2min_" + w]) for q in free if q["d2min_" + w] != ""]
        assert len(v) > 0.9 * len(free)
        assert sum(v) / len(v) == pytest.approx(s[f"d2min_{w}_mean"], rel=1e-6)
    assert sum(int(q["crack"]) for q in rows) == s["crack_powders"] > 0
    psi = [float(q["psi6"]) for q in rows if q["psi6"] != ""]
    assert all(0.0 <= p <= 1.0 + 1e-12 for p in psi) and len(psi) == 144
    assert all(math.isfinite(float(q["local_free_area"])) for q in rows)
    png = out.read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000
    assert f"{s['crack_powders']} crack powders" in r.stdout


def test_a_directory_without_checkpoints_is_refused(tmp_path):
    (tmp_path / "config.toml").write_text("")
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 2 and "no checkpoint_end_compress.bin" in r.stderr
