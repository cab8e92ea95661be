#!/usr/bin/python3
"""Pictures side by side, a row per label: e.g. the frames of a run's compression and
relaxation ends (`crumble movie RUN --frames-only --colour group`) beside its
crack_map_relax.png, for two runs (docs/fidelity.md, the sample whole before the fracture).

Usage:
    /usr/bin/python3 tools/side_by_side.py OUT.png --row "LABEL=IMG,IMG,..." [--row ...]
        [--titles "T1,T2,..."] [--width 12]

Every row must have the same number of pictures; titles name the columns.
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def parse_row(text):
    if "=" not in text:
        raise ValueError(f"--row {text!r}: needs LABEL=IMG,IMG,...")
    label, imgs = text.split("=", 1)
    files = [f for f in imgs.split(",") if f]
    if not files:
        raise ValueError(f"--row {text!r}: no pictures")
    return label, files


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--row", action="append", required=True)
    ap.add_argument("--titles", default="")
    ap.add_argument("--width", type=float, default=12.0, help="figure width, inches")
    a = ap.parse_args(argv)
    try:
        rows = [parse_row(r) for r in a.row]
    except ValueError as e:
        sys.exit(f"error: {e}")
    ncol = len(rows[0][1])
    if any(len(f) != ncol for _, f in rows):
        sys.exit("error: every --row needs the same number of pictures")
    titles = [t for t in a.titles.split(",")] if a.titles else []
    if titles and len(titles) != ncol:
        sys.exit(f"error: --titles names {len(titles)} columns, the rows have {ncol}")
    images = []
    for label, files in rows:
        try:
            images.append([mpimg.imread(f) for f in files])
        except (OSError, SyntaxError, ValueError) as e:
            sys.exit(f"error: row {label!r}: {e}")
    aspect = max(im.shape[0] / im.shape[1] for r in images for im in r)
    fig, axes = plt.subplots(len(rows), ncol, figsize=(a.width, a.width / ncol * aspect * len(rows) + 0.6),
                             squeeze=False)
    for r, ((label, _), ims) in enumerate(zip(rows, images)):
        for c, im in enumerate(ims):
            ax = axes[r][c]
            ax.imshow(im)
            ax.set_xticks([])
            ax.set_yticks([])
            if r == 0 and titles:
                ax.set_title(titles[c], fontsize=10)
            if c == 0:
                ax.set_ylabel(label, fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=150)
    print(a.out)


if __name__ == "__main__":
    main()
