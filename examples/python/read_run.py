#!/usr/bin/python3
"""Reads a finished run directory: its summary, the final state as numpy arrays, and
the crack analysis recomputed on those arrays (with other thresholds if asked).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/read_run.py runs/quick [--min-cluster 3]
        [--plot cracks.png]
"""
import argparse

import numpy as np

import crumble

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("run_dir")
ap.add_argument("--min-cluster", type=int, default=None, help="crack clusters smaller than this are dropped")
ap.add_argument("--plot", default=None, help="PNG of the powders coloured by contacts lost")
a = ap.parse_args()

run = crumble.read_run(a.run_dir)  # at checkpoint_end_fracture.bin
p = run.particles()
s = run.summary
print(f"{len(p['x'])} powders, {run.step} steps, t = {run.time:.6g} s")
def num(v):  # JSON gives 2 for 2.0, and null when no D_f was fitted
    return "none" if v is None else f"{float(v):.6g}"


print(f"summary.json: D_f = {num(s['fractal_dimension'])}, crack powders {s['crack_powders']}, "
      f"S_f = {s['free_area_fraction']}")
r = run.analyze(min_cluster=a.min_cluster)
print(f"from arrays:  D_f = {num(r['fractal_dimension'])}, crack powders {r['crack_powders']} in "
      f"{r['crack_clusters']} clusters, {r['broken_contacts']} of {r['initial_contacts']} contacts broken, "
      f"{r['fragments']} fragments (the largest {100 * r['largest_fragment_fraction']:.1f}% of the powders)")
speed = np.hypot(p["vx"], p["vy"])
print(f"speed: mean {speed.mean():.4g} m/s, max {speed.max():.4g} m/s")
if a.plot:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection
    fig, ax = plt.subplots(figsize=(6, 6))
    d = 2 * p["radius"]
    ec = EllipseCollection(d, d, 0, units="xy", offsets=np.column_stack([p["x"], p["y"]]),
                           offset_transform=ax.transData, array=r["cracks"]["lost"], cmap="inferno_r")
    ax.add_collection(ec)
    ax.autoscale_view()
    ax.set_aspect("equal")
    fig.colorbar(ec, ax=ax, label="initial contacts lost")
    fig.savefig(a.plot, dpi=120)
    print(f"plot: {a.plot}")
