"""tools/density_profile.py: a hexagonal crystal of equal touching discs has the area
fraction pi / (2 sqrt 3) = 0.9069 in its bulk; rows pulled apart near the bottom show as
a looser slab there; bad input is refused."""
import math
import os
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(REPO, "tools", "density_profile.py")
A = 1e-4


def write_crystal(path, cols=40, rows=60, gap_rows=()):
    """Hex rows of discs of radius A touching; an extra gap of A before each row in gap_rows."""
    atoms, y, n = [], A, 0
    for r in range(rows):
        if r in gap_rows:
            y += A
        for c in range(cols):
            n += 1
            atoms.append(f"{n} 1 {(2 * c + (r % 2)) * A:.9g} {y:.9g} 0 {A} 0 0 0 0 0")
        y += math.sqrt(3) * A
    with open(path, "w") as f:
        f.write(f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp ff pp\n0 {2 * cols * A}\n0 {y}\n"
                f"-1e-4 1e-4\nITEM: ATOMS id type x y z radius vx vy omegaz contacts broken\n" + "\n".join(atoms) + "\n")


def parse(line):
    bulk = float(line.split("bulk ")[1].split(";")[0])
    bottom = [float(v) for v in line.split("from the bottom: ")[1].split(";")[0].split()]
    top = [float(v) for v in line.split("from the top: ")[1].split()]
    return bulk, bottom, top


def test_crystal_and_a_loose_zone(tmp_path):
    write_crystal(tmp_path / "hex.dump")
    write_crystal(tmp_path / "loose.dump", gap_rows=(3, 4))
    out = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "hex.dump"), str(tmp_path / "loose.dump"),
                          "--csv", str(tmp_path / "p.csv")], capture_output=True, text=True, check=True).stdout
    hex_line, loose_line = out.splitlines()
    bulk, bottom, top = parse(hex_line)
    assert abs(bulk - math.pi / (2 * math.sqrt(3))) < 0.003  # the crystal, to the rows cut by the slab edges
    assert bottom[0] < bulk - 0.02 and top[0] < bulk - 0.02  # the flat ends are looser
    lb, lbot, ltop = parse(loose_line)
    assert abs(lb - bulk) < 0.003 and ltop == top  # the loose rows are near the bottom only
    assert min(lbot[1:4]) < bulk - 0.08  # rows 3 and 4, about 2.6-3.5 diameters up
    with open(tmp_path / "p.csv") as f:
        assert f.readline() == "dump,height_diameters,area_fraction\n"


def test_bad_input(tmp_path):
    (tmp_path / "x.dump").write_text("not a dump\n")
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "x.dump")], capture_output=True, text=True)
    assert r.returncode != 0 and "not a LAMMPS dump" in r.stderr
    write_crystal(tmp_path / "small.dump", rows=8)
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "small.dump")], capture_output=True, text=True)
    assert r.returncode != 0 and "under 11 slabs" in r.stderr
