#!/usr/bin/python3
"""Maps of order and motion beside the crack map of one finished run (docs/transition.md).

Usage:
    PYTHONPATH=build/release/python /usr/bin/python3 tools/field_maps.py RUN_DIR [--out PNG] [--csv CSV]
        [--title TEXT]

Reads the run's checkpoints (checkpoint_end_compress.bin, _relax.bin, _fracture.bin)
through the crumble Python module and writes, per powder (by id):
  CSV (default RUN_DIR/fields.csv): id, group (0 free, 1 black, 2 gray), x, y, radius (at
      the start of the fracture), psi6 (|psi_6|) and local_free_area there (the radical
      tessellation, analysis/packing_measures), d2min_relax (D2_min from the compression's
      end to the relaxation's) and d2min_fracture (from the relaxation's end to the
      fracture's; Falk and Langer 1998, in mean diameters squared, the run's
      analysis.d2min_cutoff), crack (a kept crack powder at the fracture's end)
  PNG (default RUN_DIR/field_maps.png): four maps at the fracture's start: |psi_6|, the
      local free area, log10 D2_min over the relaxation and over the fracture, the crack
      powders outlined in black on the last.
"""
import argparse
import csv
import math
import os
import sys

import numpy as np


def by_id(ids, values):
    """values (one per slot) reordered by powder id."""
    values = np.asarray(values)
    out = np.empty(len(ids), dtype=values.dtype)
    out[ids] = values
    return out


def fields(run_dir):
    import crumble
    start = crumble.read_run(run_dir, "checkpoint_end_relax.bin")
    comp = crumble.read_run(run_dir, "checkpoint_end_compress.bin")
    end = crumble.read_run(run_dir, "checkpoint_end_fracture.bin")
    ps = start.params
    p0, pc, p1 = start.particles(copy=True), comp.particles(copy=True), end.particles(copy=True)
    n = len(p0["id"])
    f = {k: by_id(p0["id"], p0[k]) for k in ("x", "y", "radius", "group")}
    f["id"] = np.arange(n)
    pack = start.measure_packing()
    for k in ("psi6", "local_free_area"):
        f[k] = by_id(p0["id"], np.asarray(pack["fields"][k], dtype=float))
    free = (f["group"] == 0).astype(np.uint8)
    opts = dict(cutoff=ps["analysis.d2min_cutoff"], threshold=ps["analysis.d2min_threshold"],
                range=ps["analysis.d2min_range"])

    def d2min(a, abox, b, bbox):
        m = crumble.nonaffine_motion(by_id(a["id"], a["x"]), by_id(a["id"], a["y"]), by_id(b["id"], b["x"]),
                                     by_id(b["id"], b["y"]), f["radius"], free,
                                     bbox[0], abox[1] - abox[0], bbox[1] - bbox[0], **opts)
        return np.asarray(m["d2min"], dtype=float), m

    f["d2min_relax"], m_relax = d2min(pc, comp.box, p0, start.box)
    f["d2min_fracture"], m_frac = d2min(p0, start.box, p1, end.box)
    kept = end.analyze()["cracks"]["kept"]
    f["crack"] = by_id(p1["id"], np.asarray(kept, dtype=np.uint8))
    return f, start.box, {"relax": m_relax, "fracture": m_frac}


COLUMNS = ["id", "group", "x", "y", "radius", "psi6", "local_free_area", "d2min_relax", "d2min_fracture", "crack"]


def write_csv(f, path):
    with open(path, "w", newline="") as out:
        w = csv.writer(out)
        w.writerow(COLUMNS)
        for i in range(len(f["id"])):
            row = []
            for k in COLUMNS:
                v = f[k][i]
                if k in ("id", "group", "crack"):
                    row.append(int(v))
                else:
                    row.append("" if not math.isfinite(float(v)) else f"{float(v):.9g}")
            w.writerow(row)


def draw(f, box, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection

    x, y, r = f["x"], f["y"], f["radius"]
    xlo, xhi = box[0], box[1]
    lx = xhi - xlo
    x = xlo + np.mod(x - xlo, lx)
    ylo, yhi = float(np.min(y - r)), float(np.max(y + r))
    aspect = (yhi - ylo) / lx
    panels = [("psi6", "|psi_6| at the fracture's start", "viridis", (0.0, 1.0), False),
              ("local_free_area", "local free area at the fracture's start", "magma", None, False),
              ("d2min_relax", "log10 D2_min over the relaxation", "inferno", None, True),
              ("d2min_fracture", "log10 D2_min over the fracture (cracks outlined)", "inferno", None, True)]
    fig, axes = plt.subplots(1, 4, figsize=(4 * 4.2, 4.2 * aspect + 0.9), squeeze=False)
    for ax, (key, label, cmap, lim, log) in zip(axes.flat, panels):
        v = np.asarray(f[key], dtype=float)
        if log:
            v = np.log10(np.where(v > 0, v, np.nan))
        ok = np.isfinite(v) & (f["group"] == 0)
        lo, hi = lim if lim else (np.nanpercentile(v[ok], 2), np.nanpercentile(v[ok], 98)) if ok.any() else (0, 1)
        layers = EllipseCollection(2 * r[~ok], 2 * r[~ok], 0, units="xy", offsets=np.c_[x[~ok], y[~ok]],
                                   transOffset=ax.transData, facecolors="0.8", edgecolors="none")
        ax.add_collection(layers)
        col = EllipseCollection(2 * r[ok], 2 * r[ok], 0, units="xy", offsets=np.c_[x[ok], y[ok]],
                                transOffset=ax.transData, cmap=cmap, edgecolors="none")
        col.set_array(v[ok])
        col.set_clim(lo, hi)
        ax.add_collection(col)
        if key == "d2min_fracture":
            c = f["crack"].astype(bool)
            ax.add_collection(EllipseCollection(2 * r[c], 2 * r[c], 0, units="xy", offsets=np.c_[x[c], y[c]],
                                                transOffset=ax.transData, facecolors="none", edgecolors="k",
                                                linewidths=0.3))
        ax.set_xlim(xlo, xhi)
        ax.set_ylim(ylo, yhi)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(label, fontsize=8)
        fig.colorbar(col, ax=ax, fraction=0.046, pad=0.02).ax.tick_params(labelsize=6)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", help="PNG (default RUN_DIR/field_maps.png)")
    ap.add_argument("--csv", help="CSV (default RUN_DIR/fields.csv)")
    ap.add_argument("--title", default=None, help="the figure's title (default: the run directory's name)")
    a = ap.parse_args(argv)
    for ck in ("config.toml", "checkpoint_end_compress.bin", "checkpoint_end_relax.bin", "checkpoint_end_fracture.bin"):
        if not os.path.exists(os.path.join(a.run_dir, ck)):
            ap.error(f"{a.run_dir}: no {ck} (a finished run of the three stages is needed)")
    try:
        import crumble  # noqa: F401
    except ImportError:
        ap.error("the crumble Python module is not importable: PYTHONPATH=build/release/python (or install crumble)")
    f, box, m = fields(a.run_dir)
    csv_path = a.csv or os.path.join(a.run_dir, "fields.csv")
    png = a.out or os.path.join(a.run_dir, "field_maps.png")
    write_csv(f, csv_path)
    title = a.title if a.title is not None else os.path.basename(os.path.normpath(a.run_dir))
    draw(f, box, png, title)
    free = f["group"] == 0
    print(f"{int(free.sum())} free powders; |psi_6| mean {np.nanmean(f['psi6'][free]):.3f}; D2_min mean over the "
          f"relaxation {m['relax']['mean']}, over the fracture {m['fracture']['mean']}; "
          f"{int(f['crack'].sum())} crack powders")
    print(f"written: {png}, {csv_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
