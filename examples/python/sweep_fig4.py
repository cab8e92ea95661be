#!/usr/bin/python3
"""A small sweep over chi and Delta run from Python, and the paper's Fig. 4 (fractal
dimension D_f of the cracks against Delta, one line per chi) drawn from it.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/sweep_fig4.py --out runs/py_sweep

Every point is a run of the 3-stage experiment in OUT/chi<chi>_delta<delta>/; the
table goes to OUT/sweep.csv and the figure to OUT/fig4.png. The defaults (16 x 16
powders, 8 points) take about half a minute; the paper's sample is 200 x 200.
"""
import argparse
import csv
import os

import crumble


def parse():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="runs/py_sweep")
    ap.add_argument("--n", type=int, default=16, help="powders per row and column")
    ap.add_argument("--chi", type=float, nargs="+", default=[1.0, 2.0], help="adhesion chi [%%]")
    ap.add_argument("--delta", type=float, nargs="+", default=[0.0, 1.0, 2.0, 3.0], help="radius spread [%%]")
    ap.add_argument("--max-strain", type=float, default=0.15, help="fracture stage strain limit")
    ap.add_argument("--seed", type=int, default=3)
    return ap.parse_args()


def case(a, chi, delta):
    return crumble.from_dict({
        "sample": {"nx": a.n, "ny": a.n, "delta": delta, "seed": a.seed},
        "contact": {"chi": chi, "branch": "unloading"},
        "stage": [{"type": "compress", "check_every": 500}, {"type": "relax", "cycles": 0.25},
                  {"type": "fracture", "max_strain": a.max_strain}],
    })


def main():
    a = parse()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for chi in a.chi:
        for delta in a.delta:
            run_dir = os.path.join(a.out, f"chi{chi:g}_delta{delta:g}")
            x = crumble.Experiment(case(a, chi, delta), run_dir, force=True)
            x.run()
            r = x.analyze()
            rows.append({"chi": chi, "delta": delta, "fractal_dimension": r["fractal_dimension"],
                         "fractal_fit_r2": r["fractal_fit_r2"], "crack_powders": r["crack_powders"],
                         "free_area_fraction": r["free_area_fraction"], "fragments": r["fragments"]})
            print(f"chi = {chi:g}%, Delta = {delta:g}%: D_f = {r['fractal_dimension']}, "
                  f"{r['crack_powders']} crack powders, S_f = {r['free_area_fraction']:.4f}")
    with open(os.path.join(a.out, "sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 4))
    for chi in a.chi:
        pts = [(r["delta"], r["fractal_dimension"]) for r in rows if r["chi"] == chi and r["fractal_dimension"]]
        if pts:
            ax.plot(*zip(*pts), "o-", label=rf"$\chi$ = {chi:g}%")
    ax.set_xlabel(r"$\Delta$ [%]")
    ax.set_ylabel(r"$D_{\rm f}$")
    ax.set_title(f"Fig. 4 ({a.n} x {a.n} powders)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig4.png"), dpi=120)
    print(f"table: {a.out}/sweep.csv, figure: {a.out}/fig4.png")


if __name__ == "__main__":
    main()
