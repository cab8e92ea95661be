"""tools/box_window.py on a tiny run: the run is left as it was, the default reading is
summary.json's, and with --min-size 1 --min-occupancy 8 (the defaults) the other
reading equals it."""
import json
import os
import subprocess
import sys

from conftest import CRUMBLE, ROOT

SCRIPT = os.path.join(ROOT, "tools", "box_window.py")


def run_tool(args):
    r = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def rows(text):
    """The per-run table's rows as lists of cells."""
    out = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) >= 7 and cells[1] not in ("chi", "---", "Delta") and not cells[0].isdigit():
            out.append(cells)
    return out


def test_default_window_reproduces_the_summary_and_leaves_the_run(tiny_run, tmp_path):
    summary = (tiny_run / "summary.json").read_text()
    d_f = json.loads(summary)["fractal_dimension"]
    same = rows(run_tool([str(tiny_run), "--exe", CRUMBLE, "--scratch", str(tmp_path / "a"),
                          "--min-size", "1", "--min-occupancy", "8"]))
    assert len(same) == 1
    assert float(same[0][5]) == round(d_f, 3) and same[0][6] == same[0][5]
    other = rows(run_tool([str(tiny_run), "--exe", CRUMBLE, "--scratch", str(tmp_path / "b"),
                           "--min-size", "1,0.125"]))
    assert len(other[0]) == 8  # run, chi, Delta, seed, crack powders, default, two windows
    # From an eighth of a diameter the discs' own area enters: a steeper slope than from one.
    assert float(other[0][6]) < float(other[0][7])
    assert (tiny_run / "summary.json").read_text() == summary
    written = json.loads((tmp_path / "b" / "min0.125_occ0" / "run" / "summary.json").read_text())
    assert abs(written["box_sizes"][0] - 0.125 * 2e-4) < 0.01 * 2e-4  # the smallest box: d / 8


def test_runs_without_a_checkpoint_are_skipped(tmp_path):
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path), "--exe", CRUMBLE], capture_output=True, text=True)
    assert r.returncode != 0 and "skipped" in r.stderr


def test_figure_is_a_png(tiny_run, tmp_path):
    fig = tmp_path / "fig.png"
    run_tool([str(tiny_run), "--exe", CRUMBLE, "--scratch", str(tmp_path / "c"), "--min-size", "0.125",
              "--figure", str(fig)])
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
