#!/usr/bin/python3
"""Fig. 3 at the paper's size: the crack maps of three runs side by side, one label each.

    /usr/bin/python3 tools/fig3_paper.py OUT.png RUN_DIR LABEL [RUN_DIR LABEL ...] [--width PX]

Each RUN_DIR holds the crack_map.png that `crumble run` writes; each panel is scaled to
PX pixels wide (default 520) with its label above it. Used for
docs/results/paper_200x200/fig3_200x200.png (seed 1 at Delta 0, 1.4 and 3).
"""
import os
import sys

from PIL import Image, ImageDraw


def main(argv):
    width = 520
    if "--width" in argv:
        i = argv.index("--width")
        width = int(argv[i + 1])
        del argv[i:i + 2]
    if len(argv) < 3 or len(argv) % 2 != 1:
        sys.exit(__doc__)
    out, pairs = argv[0], list(zip(argv[1::2], argv[2::2]))
    panels = []
    for run, label in pairs:
        im = Image.open(os.path.join(run, "crack_map.png")).convert("RGB")
        h = round(im.height * width / im.width)
        panels.append((im.resize((width, h), Image.LANCZOS), label))
    band, gap = 28, 12
    H = band + max(p.height for p, _ in panels)
    W = len(panels) * width + (len(panels) - 1) * gap
    canvas = Image.new("RGB", (W, H), "white")
    draw = ImageDraw.Draw(canvas)
    for k, (p, label) in enumerate(panels):
        x = k * (width + gap)
        canvas.paste(p, (x, band))
        draw.text((x + 4, 8), label, fill="black")
    canvas.save(out, optimize=True)


if __name__ == "__main__":
    main(sys.argv[1:])
