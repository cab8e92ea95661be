"""tools/side_by_side.py: a 2 x 3 grid of pictures with row labels and column titles,
and its error exits."""
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "tools", "side_by_side.py")


def pictures(tmp_path, n):
    out = []
    for k in range(n):
        p = tmp_path / f"p{k}.png"
        img = np.zeros((20, 40, 3))
        img[:, :, k % 3] = 1.0
        mpimg.imsave(p, img)
        out.append(str(p))
    return out


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def test_grid(tmp_path):
    p = pictures(tmp_path, 3)
    out = tmp_path / "grid.png"
    r = run(str(out), "--row", "chi 1=" + ",".join(p), "--row", "chi 5=" + ",".join(reversed(p)),
            "--titles", "compressed,relaxed,damage", "--width", "6")
    assert r.returncode == 0, r.stderr
    img = mpimg.imread(out)
    # 6 inches at 150 dpi; two rows of 2:1 pictures, three to a row, plus the title space
    assert img.shape[1] == 900
    assert 250 < img.shape[0] < 500
    # the picture colours are there: pure red, green and blue pixels
    flat = img[:, :, :3].reshape(-1, 3)
    for c in range(3):
        e = np.zeros(3)
        e[c] = 1.0
        assert (np.abs(flat - e).sum(axis=1) < 0.05).sum() > 100


def test_errors(tmp_path):
    p = pictures(tmp_path, 2)
    out = str(tmp_path / "x.png")
    r = run(out, "--row", "a=" + ",".join(p), "--row", "b=" + p[0])
    assert r.returncode != 0 and "same number" in r.stderr
    r = run(out, "--row", "nolabel")
    assert r.returncode != 0 and "LABEL=IMG" in r.stderr
    r = run(out, "--row", "a=" + ",".join(p), "--titles", "one")
    assert r.returncode != 0 and "--titles" in r.stderr
    r = run(out, "--row", "a=" + str(tmp_path / "missing.png"))
    assert r.returncode != 0 and "row 'a'" in r.stderr
