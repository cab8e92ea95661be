# The VTU snapshots and snapshots.pvd read back by VTK itself (Debian's python3-vtk9):
# point count, every array, the time values, and the values against the LAMMPS dump.
import pathlib

import numpy as np
import pytest

from conftest import read_dump

vtk = pytest.importorskip("vtk")
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

ARRAYS = {"id": (1, "long long"), "radius": (1, "double"), "velocity": (3, "double"), "omega": (1, "double"),
          "group": (1, "int"), "contacts": (1, "int"), "broken": (1, "int")}


def pvd_entries(run):
    p = vtk.vtkXMLDataParser()
    p.SetFileName(str(run / "snapshots.pvd"))
    assert p.Parse() == 1
    root = p.GetRootElement()
    assert root.GetName() == "VTKFile" and root.GetAttribute("type") == "Collection"
    col = root.GetNestedElement(0)
    return [(float(col.GetNestedElement(k).GetAttribute("timestep")), col.GetNestedElement(k).GetAttribute("file"))
            for k in range(col.GetNumberOfNestedElements())]


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    assert r.GetErrorCode() == 0
    g = r.GetOutput()
    assert g is not None
    return g


def point_arrays(g):
    pd = g.GetPointData()
    return {pd.GetArrayName(i): pd.GetArray(i) for i in range(pd.GetNumberOfArrays())}


def test_pvd_lists_every_snapshot_in_time_order(tiny_run):
    entries = pvd_entries(tiny_run)
    files = sorted(p.name for p in (tiny_run / "snapshots").glob("*.vtu"))
    assert sorted(pathlib.Path(f).name for _, f in entries) == files
    times = [t for t, _ in entries]
    assert times == sorted(times)
    # output.snapshot_interval = 2e-4 s over ~4e-3 s of simulated time, plus the stage ends
    assert len(entries) >= 15
    kinds = {pathlib.Path(f).name.rsplit("_", 1)[0] for _, f in entries}
    assert {"compress", "relax", "fracture", "end_compress", "end_relax", "end_fracture"} <= kinds


def test_every_vtu_reads_back_with_its_arrays_and_time(tiny_run):
    for t, f in pvd_entries(tiny_run):
        g = read_vtu(tiny_run / f)
        assert g.GetNumberOfPoints() == 144
        assert g.GetNumberOfCells() == 144
        arrays = point_arrays(g)
        assert set(arrays) == set(ARRAYS)
        for name, (comps, typ) in ARRAYS.items():
            assert arrays[name].GetNumberOfComponents() == comps, name
            assert arrays[name].GetDataTypeAsString() == typ, name
            assert arrays[name].GetNumberOfTuples() == 144, name
        fd = g.GetFieldData()
        assert fd.GetArray("TIME").GetValue(0) == pytest.approx(t, rel=1e-9)
        step = fd.GetArray("STEP").GetValue(0)
        assert f.endswith(f"_{step:09d}.vtu")


def test_vtu_values_equal_the_dump(tiny_run):
    for _, f in pvd_entries(tiny_run):
        g = read_vtu(tiny_run / f)
        a = {k: vtk_to_numpy(v) for k, v in point_arrays(g).items()}
        pos = vtk_to_numpy(g.GetPoints().GetData())
        step, _, _, names, rows = read_dump(tiny_run / f.replace(".vtu", ".dump"))
        d = np.array(rows)
        col = {n: d[:, k] for k, n in enumerate(names)}
        np.testing.assert_array_equal(a["id"] + 1, col["id"])  # dump ids from 1
        np.testing.assert_array_equal(pos[:, 0], col["x"])  # binary: the exact doubles
        np.testing.assert_array_equal(pos[:, 1], col["y"])
        assert np.all(pos[:, 2] == 0)
        np.testing.assert_array_equal(a["velocity"][:, 0], col["vx"])
        np.testing.assert_array_equal(a["group"] + 1, col["type"])
        np.testing.assert_array_equal(a["contacts"], col["contacts"])
        np.testing.assert_array_equal(a["broken"], col["broken"])
        np.testing.assert_allclose(a["radius"], col["radius"], rtol=1e-9)
    # the fracture breaks contacts: some powders carry them at the end
    assert a["broken"].sum() > 0
    assert sorted(a["id"].tolist()) == list(range(144))


def test_ascii_vtu_holds_the_same_values(tiny_run, tiny_run_ascii):
    entries = pvd_entries(tiny_run)
    assert pvd_entries(tiny_run_ascii) == entries
    t, f = entries[-1]
    text = (tiny_run_ascii / f).read_text()
    assert 'format="ascii"' in text and "AppendedData" not in text
    assert "AppendedData" in (tiny_run / f).read_bytes().decode("latin-1")
    gb, ga = read_vtu(tiny_run / f), read_vtu(tiny_run_ascii / f)
    assert ga.GetNumberOfPoints() == gb.GetNumberOfPoints() == 144
    np.testing.assert_allclose(vtk_to_numpy(ga.GetPoints().GetData()), vtk_to_numpy(gb.GetPoints().GetData()),
                               rtol=1e-9, atol=0)
    ab, aa = point_arrays(gb), point_arrays(ga)
    assert set(aa) == set(ab)
    for name in ARRAYS:
        np.testing.assert_allclose(vtk_to_numpy(aa[name]), vtk_to_numpy(ab[name]), rtol=1e-9, atol=1e-300, err_msg=name)
    assert ga.GetFieldData().GetArray("TIME").GetValue(0) == gb.GetFieldData().GetArray("TIME").GetValue(0)
