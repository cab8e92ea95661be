#!/usr/bin/python3
"""Area fraction of a packing against height, from a snapshot's LAMMPS dump (a run's
snapshots/*.dump), in slabs of SLAB mean diameters counted from the bottom and from the
top of the packing: where it is looser than its bulk (e.g. beside the boundary layers).

Usage: /usr/bin/python3 tools/density_profile.py DUMP... [--slab 2] [--slabs 7] [--csv FILE]

Each disc's area is spread over height along its chords (no aliasing with the rows of a
layered packing); the bulk is the median slab away from both ends (five slabs in from
each). One line per dump on stdout: the bulk, then the first --slabs slabs from the
bottom and from the top; --csv writes the whole profile (fine bins of 1/40 diameter).
"""
import argparse
import sys

import numpy as np


def read_dump(path):
    """(x extent, y, radius) of the atoms of a crumble LAMMPS dump."""
    with open(path) as f:
        lines = f.read().split("\n")
    try:
        i = next(k for k, l in enumerate(lines) if l.startswith("ITEM: BOX BOUNDS"))
        xlo, xhi = map(float, lines[i + 1].split())
        head = next(k for k, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    except (StopIteration, ValueError):
        sys.exit(f"{path}: not a LAMMPS dump with BOX BOUNDS and ATOMS sections")
    cols = lines[head].split()[2:]
    if "y" not in cols or "radius" not in cols:
        sys.exit(f"{path}: the ATOMS section has no y or radius column ({' '.join(cols)})")
    m = np.array([[float(v) for v in l.split()] for l in lines[head + 1:] if l.strip()])
    return xhi - xlo, m[:, cols.index("y")], m[:, cols.index("radius")]


def profile(width, y, a, bins_per_diameter=40):
    """(bin height, area fraction per bin from the packing's lowest to highest point)."""
    d = 2.0 * a.mean()
    y0 = (y - a).min()
    h = d / bins_per_diameter
    nb = int(((y + a).max() - y0) / h) + 1
    prof = np.zeros(nb)
    k = 20  # chord samples per radius
    off = (np.arange(2 * k) + 0.5) / k - 1.0
    for yi, ai in zip(y, a):
        w = 2.0 * ai * np.sqrt(1.0 - off ** 2) * (ai / k)  # chord length x strip height
        np.add.at(prof, np.minimum(nb - 1, ((yi + off * ai - y0) / h).astype(int)), w)
    return h, prof / (h * width)


def slabs(phi, per):
    return [float(phi[k:k + per].mean()) for k in range(0, len(phi) - per + 1, per)]


def slab_profile(path, slab):
    """(height bin, fine profile, slabs from the bottom, slabs from the top, bulk) of a
    dump, in slabs of `slab` mean diameters; ValueError if the packing is under 11 slabs high."""
    width, y, r = read_dump(path)
    h, phi = profile(width, y, r)
    per = max(1, int(round(slab * 40)))
    bottom, top = slabs(phi, per), slabs(phi[::-1], per)
    if len(bottom) < 11:
        raise ValueError(f"{path}: the packing is under 11 slabs of {slab:g} diameters high")
    return h / (2.0 * r.mean()), phi, bottom, top, float(np.median(bottom[5:-5]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dumps", nargs="+")
    ap.add_argument("--slab", type=float, default=2.0, help="slab thickness in mean diameters")
    ap.add_argument("--slabs", type=int, default=7, help="slabs shown from each end")
    ap.add_argument("--csv")
    a = ap.parse_args(argv)
    if a.slab <= 0 or a.slabs < 1:
        sys.exit("--slab must be > 0 and --slabs >= 1")
    rows = []
    for path in a.dumps:
        try:
            hd, phi, bottom, top, bulk = slab_profile(path, a.slab)
        except ValueError as e:
            sys.exit(str(e))
        print(f"{path}: bulk {bulk:.3f}; from the bottom: " + " ".join(f"{v:.3f}" for v in bottom[:a.slabs]) +
              "; from the top: " + " ".join(f"{v:.3f}" for v in top[:a.slabs]))
        rows += [(path, (k + 0.5) * hd, v) for k, v in enumerate(phi)]
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("dump,height_diameters,area_fraction\n")
            for p, z, v in rows:
                f.write(f"{p},{z:.4f},{v:.5f}\n")


if __name__ == "__main__":
    main()
