"""tools/reanalyze.py on a tiny run: the run is left as it was, its own reading is
summary.json's, and the other reading is that of `crumble analyze` with the settings
(every cluster kept: the crack powders before the cut)."""
import json
import os
import subprocess
import sys

from conftest import CRUMBLE, ROOT

SCRIPT = os.path.join(ROOT, "tools", "reanalyze.py")


def run_tool(args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def per_run_rows(text):
    out = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 14 and cells[1] not in ("chi", "---"):
            out.append(cells)
    return out


def test_other_settings_reanalyze_a_copy(tiny_run, tmp_path):
    summary = (tiny_run / "summary.json").read_text()
    own = json.loads(summary)
    r = run_tool([str(tiny_run), "--exe", CRUMBLE, "--scratch", str(tmp_path), "--set", "analysis.min_cluster=1"])
    assert r.returncode == 0, r.stderr
    rows = per_run_rows(r.stdout)
    assert len(rows) == 1
    assert int(rows[0][4]) == own["crack_powders"]
    assert int(rows[0][5]) == own["crack_powders_before_cut"]
    assert (tiny_run / "summary.json").read_text() == summary
    copy = json.loads((tmp_path / "min_cluster-1" / "run" / "summary.json").read_text())
    assert copy["parameters"]["analysis.min_cluster"] == 1


def test_a_setting_is_required_and_bad_keys_fail(tiny_run, tmp_path):
    assert run_tool([str(tiny_run), "--exe", CRUMBLE]).returncode != 0
    r = run_tool([str(tiny_run), "--exe", CRUMBLE, "--scratch", str(tmp_path), "--set", "contact.chi=3"])
    assert r.returncode != 0 and "analysis" in r.stderr
