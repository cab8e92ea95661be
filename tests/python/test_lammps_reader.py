# The LAMMPS dumps read by LAMMPS itself (Debian's lammps, `read_dump`): atom count,
# ids from 1, types and positions.
import os
import shutil
import subprocess

import numpy as np
import pytest

from conftest import read_dump

LMP = shutil.which("lmp")
pytestmark = pytest.mark.skipif(LMP is None, reason="lmp (Debian's lammps) not installed")

SCRIPT = """units si
dimension 2
boundary p {yb} p
atom_style sphere
region b block 0 1 0 1 -1e-4 1e-4
create_box 3 b
read_dump {dump} {step} x y vx vy box yes add keep
print "NATOMS $(count(all))"
write_dump all custom {out} id type x y vx vy modify sort id format float %.17g
"""


def lammps_read(dump, tmp_path):
    step, bounds, _, _, _ = read_dump(dump)
    out = tmp_path / "lammps_out.dump"
    script = tmp_path / "in.read"
    script.write_text(SCRIPT.format(yb="p" if bounds[1] == "pp" else "f", dump=dump, step=step, out=out))
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
    r = subprocess.run([LMP, "-in", str(script), "-log", "none", "-screen", "none"], capture_output=True, text=True,
                       env=env, cwd=tmp_path, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    return read_dump(out)


@pytest.mark.parametrize("which", ["first", "end_fracture"])
def test_lammps_reads_atom_count_ids_types_and_positions(tiny_run, tmp_path, which):
    dumps = sorted((tiny_run / "snapshots").glob("*.dump"), key=lambda p: int(p.stem.rsplit("_", 1)[1]))
    dump = dumps[0] if which == "first" else next(p for p in dumps if p.name.startswith("end_fracture"))
    step, _, box, names, rows = read_dump(dump)
    ours = np.array(rows)
    col = {n: ours[:, k] for k, n in enumerate(names)}
    lstep, _, lbox, lnames, lrows = lammps_read(dump, tmp_path)
    assert lstep == step
    assert lnames == ["id", "type", "x", "y", "vx", "vy"]
    lam = np.array(lrows)
    assert lam.shape == (144, 6)  # every powder became an atom
    order = np.argsort(col["id"])
    np.testing.assert_array_equal(lam[:, 0], np.arange(1, 145))  # ids 1..N, as LAMMPS wants them
    np.testing.assert_array_equal(lam[:, 0], col["id"][order])
    np.testing.assert_array_equal(lam[:, 1], col["type"][order])
    # the box LAMMPS took from the dump header
    assert lbox[0] == pytest.approx(box[0], rel=1e-12) and lbox[1] == pytest.approx(box[1], rel=1e-12)
    # positions: LAMMPS wraps x into the periodic box; equal modulo the box width
    lx = box[0][1] - box[0][0]
    dx = lam[:, 2] - col["x"][order]
    np.testing.assert_allclose(dx - lx * np.round(dx / lx), 0, atol=1e-15)
    np.testing.assert_array_equal(lam[:, 3], col["y"][order])
    np.testing.assert_array_equal(lam[:, 4], col["vx"][order])
    np.testing.assert_array_equal(lam[:, 5], col["vy"][order])
