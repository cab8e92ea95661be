# The Python module: cases from TOML files and dicts with the command line's errors,
# the experiment by stage, by steps and whole (bit-identical to `crumble run`), the
# state as numpy views, and the analysis giving the numbers of summary.json.
import json
import math
import os
import pathlib

import numpy as np
import pytest

from conftest import ROOT, TINY_CASE, read_dump, run_crumble

crumble = pytest.importorskip("crumble")


def test_load_reads_every_key_with_defaults():
    case = crumble.load(ROOT / "examples" / "quick.toml")
    assert case["sample.nx"] == 48 and case["sample.ny"] == 48
    assert case["material.E"] == 4.9e9  # a default
    assert [s["type"] for s in case.stages] == ["compress", "relax", "fracture"]
    assert case["stage.2.max_strain"] == case.stages[2]["max_strain"]
    assert set(case.values()) == {p["key"] for p in crumble.parameter_table() if not p["key"].startswith("stage.")}


def test_from_dict_equals_the_same_keys_in_a_file(tmp_path):
    d = {"sample": {"nx": 12, "ny": 12, "delta": 1.0, "seed": 3}, "contact.chi": 1.0,
         "contact": {"branch": "unloading"},
         "stage": [{"type": "compress", "check_every": 500, "settle": "none"}, {"type": "relax", "cycles": 0.25},
                   {"type": "fracture", "max_strain": 0.15}],
         "output": {"timeseries_every": 100, "snapshot_interval": 2.0e-4}}
    a = crumble.from_dict(d)
    (tmp_path / "tiny.toml").write_text(TINY_CASE)
    b = crumble.load(tmp_path / "tiny.toml")
    assert a.values() == b.values()
    assert a.stages == b.stages
    assert a.to_toml() == b.to_toml()


@pytest.mark.parametrize("table,key,value,message", [
    ("sample", "nxx", 3, "unknown key 'sample.nxx'; nearest valid: sample.nx"),
    ("sample", "nx", "twelve", "'sample.nx' must be an integer"),
    ("contact", "chi", 80.0, "'contact.chi' = 80 is out of range [0, 50] %"),
    ("contact", "branch", "sideways", "'contact.branch' = \"sideways\" is not one of: velocity, unloading"),
])
def test_errors_are_the_command_lines_and_name_the_key(tmp_path, table, key, value, message):
    with pytest.raises(crumble.ConfigError, match=None) as e:
        crumble.from_dict({table: {key: value}, "stage": [{"type": "compress"}]})
    assert message in str(e.value)
    assert isinstance(e.value, ValueError)
    # the same case as a file: the same message from load() and from `crumble run`
    toml = f"[{table}]\n{key} = {json.dumps(value)}\n[[stage]]\ntype = \"compress\"\n"
    (tmp_path / "bad.toml").write_text(toml)
    with pytest.raises(crumble.ConfigError) as f:
        crumble.load(tmp_path / "bad.toml")
    cli = run_crumble(["run", str(tmp_path / "bad.toml"), "--out", str(tmp_path / "out")])
    assert cli.returncode == 2
    assert cli.stderr.strip() == f"error: {f.value}"
    assert message in str(f.value) and "bad.toml:2" in str(f.value)


def test_from_dict_without_stages_is_the_papers_experiment():
    case = crumble.from_dict({"sample": {"nx": 12, "ny": 12}})
    paper = crumble.load(ROOT / "examples" / "paper.toml")
    assert [s["type"] for s in case.stages] == ["compress", "relax", "fracture"]
    assert case.stages == paper.stages  # paper.toml's stages are the defaults
    assert case.stages[1]["gamma0"] == 2.35e-2 and case.stages[2]["pressure"] == 10.0
    case.validate()


def test_an_out_of_range_message_ends_at_the_range():
    with pytest.raises(crumble.ConfigError) as e:
        crumble.from_dict({"sample": {"nx": -3}})
    assert str(e.value) == "dict: 'sample.nx' = -3 is out of range [0, 1000000]"
    with pytest.raises(crumble.ConfigError) as e:
        crumble.from_dict({"sample": {"nx": 12, "ny": 12}}).set("sample.ny", -3)
    assert str(e.value).endswith("'sample.ny' = -3 is out of range [0, 1000000]")


def test_one_writer_per_run_directory(tmp_path):
    case = crumble.from_dict({"sample": {"nx": 12, "ny": 12}})
    out = tmp_path / "run"
    x = crumble.Experiment(case, out, threads=1)
    holder = f"is being written by another process (pid {os.getpid()}, which holds {out / '.lock'})"
    with pytest.raises(crumble.ConfigError) as e:
        crumble.Experiment(case, out, force=True)
    assert holder in str(e.value)
    cli = run_crumble(["run", "--resume", str(out)])  # another process
    assert cli.returncode == 2 and holder in cli.stderr
    assert (out / "config.toml").exists()
    del x  # the lock goes with the experiment
    crumble.Experiment(case, out, force=True)


def test_set_checks_like_dash_dash_set():
    case = crumble.from_dict({"sample": {"nx": 12, "ny": 12}, "stage": [{"type": "fracture"}]})
    case.set("contact.chi", 2.5).set("stage.fracture.max_strain", 0.05)
    assert case["contact.chi"] == 2.5 and case.stages[0]["max_strain"] == 0.05
    with pytest.raises(crumble.ConfigError, match="'contact.chi' = -1 is out of range"):
        case.set("contact.chi", -1.0)
    with pytest.raises(crumble.ConfigError, match="contact.chj"):
        case.set("contact.chj", 1.0)
    with pytest.raises(crumble.ConfigError, match="boundary.layer"):  # consistency, as `crumble run` checks
        crumble.from_dict({"sample": {"nx": 4, "ny": 4}, "boundary": {"layer": 3.0},
                           "stage": [{"type": "relax"}]}).validate()


@pytest.fixture(scope="module")
def py_run(tmp_path_factory):
    """The tiny case run from Python: one stage, then steps, then the rest, with progress."""
    out = tmp_path_factory.mktemp("py") / "run"
    case = crumble.load(_tiny_file(tmp_path_factory))
    x = crumble.Experiment(case, out, threads=1)
    log = {"stage0": x.stage, "step0": x.step}
    assert x.run_stage() == 0
    log.update(after_compress=(x.stage_index, x.stage, x.step, [s["type"] for s in x.stages_done]))
    s = x.step
    assert x.run_steps(500) == 0
    log.update(after_steps=(x.stage, x.step - s))
    seen = []
    assert x.run(progress=lambda e: seen.append((e.step, e.stage)), every=1000) == 0
    log.update(progress=seen)
    return x, out, log


def _tiny_file(factory):
    p = factory.mktemp("case") / "tiny.toml"
    p.write_text(TINY_CASE)
    return p


def test_run_by_stage_steps_and_whole(py_run):
    x, out, log = py_run
    assert log["stage0"] == "compress" and log["step0"] == 0
    idx, stage, step, done = log["after_compress"]
    assert (idx, stage, done) == (1, "relax", ["compress"])
    assert step == x.stages_done[0]["steps"] > 0
    assert log["after_steps"] == ("relax", 500)
    steps = [s for s, _ in log["progress"]]
    assert steps == sorted(steps) and len(steps) >= 4
    assert x.finished and x.stage is None
    assert [s["type"] for s in x.stages_done] == ["compress", "relax", "fracture"]
    assert x.step == sum(s["steps"] for s in x.stages_done)
    assert (out / "summary.json").exists() and (out / "crack_map.png").exists()


def test_python_run_is_bit_identical_to_crumble_run(py_run, tiny_run):
    x, out, _ = py_run
    a = json.loads((out / "summary.json").read_text())
    b = json.loads((tiny_run / "summary.json").read_text())
    for k in ("steps", "fractal_dimension", "fractal_fit_r2", "free_area_fraction", "crack_powders",
              "crack_clusters", "broken_contacts", "box_counts"):
        assert a[k] == b[k], k
    assert (out / "timeseries.csv").read_text() == (tiny_run / "timeseries.csv").read_text()


def test_state_arrays_are_views_of_the_engine(py_run, tiny_run):
    x, _, _ = py_run
    p = x.particles()
    assert len(p["x"]) == 144
    assert not p["x"].flags.writeable and not p["x"].flags.owndata
    assert np.shares_memory(p["x"], x.particles()["x"])  # no copy
    c = x.particles(copy=True)
    assert c["x"].flags.writeable and not np.shares_memory(c["x"], p["x"])
    assert p["x"].dtype == np.float64 and p["group"].dtype == np.uint8 and p["id"].dtype == np.int64
    np.testing.assert_array_equal(x.positions(), np.column_stack([p["x"], p["y"]]))
    assert sorted(p["group"].tolist()).count(0) == 72  # free powders between the layers (36 black, 36 gray)
    # the same state as the CLI run's last dump (ids from 1 there)
    dump = next((tiny_run / "snapshots").glob("end_fracture_*.dump"))
    _, _, _, names, rows = read_dump(dump)
    d = np.array(rows)
    by_id = {int(r[names.index("id")]) - 1: r for r in d}
    for k in range(144):
        r = by_id[int(p["id"][k])]
        assert (p["x"][k], p["y"][k], p["vx"][k]) == (r[names.index("x")], r[names.index("y")], r[names.index("vx")])
    cl = x.contacts()
    n = len(cl["i"])
    assert n > 0 and all(len(cl[k]) == n for k in cl)
    assert np.shares_memory(cl["ds"], x.contacts()["ds"])
    assert int(cl["touching"].sum()) == len(x.touching_pairs())
    assert np.all(cl["dmax"][cl["touching"] == 1] > 0)  # history: the largest overlap of touching pairs
    assert np.all(cl["i"] < 144) and np.all(cl["j"] < 144)


def test_analysis_on_arrays_gives_summary_json(tiny_run):
    r = crumble.read_run(tiny_run)
    s = r.summary
    a = r.analyze()
    for k in ("crack_powders", "crack_clusters", "crack_powders_before_cut", "dropped_clusters",
              "initial_contacts", "broken_contacts"):
        assert a[k] == s[k], k
    assert s["crack_powders"] > 0 and s["broken_contacts"] > 0
    assert a["fractal_dimension"] == s["fractal_dimension"]
    assert a["fractal_fit_r2"] == s["fractal_fit_r2"]
    assert a["box_counts"].tolist() == s["box_counts"]
    np.testing.assert_array_equal(a["box_sizes"], s["box_sizes"])
    assert a["free_area_fraction"] == s["free_area_fraction"]
    # free area from arrays, at the end of relaxation (eq. 4: the box width times the packing height)
    e = crumble.read_run(tiny_run, "checkpoint_end_relax.bin")
    p = e.particles()
    xlo, xhi = e.box[:2]
    height = np.max(p["y"] + p["radius"]) - np.min(p["y"] - p["radius"])
    assert crumble.free_area_fraction(p["radius"], (xhi - xlo) * height) == pytest.approx(s["free_area_fraction"],
                                                                                             rel=1e-14)
    # fragments of the final network, as summary.json has them
    for k in ("fragments", "fragments_min_cluster", "largest_fragment_fraction", "second_fragment_fraction"):
        assert a[k] == s[k], k
    assert a["fragment_sizes"].sum() == 144 and a["fragment_sizes"][0] > 72  # the layers hold one big piece


def test_packing_measures_on_arrays_give_summary_json(tiny_run):
    # psi_6 and local free area of the packing at the start of fracture, the crack powders
    # (by id) of its end: the numbers of summary.json.
    s = json.loads((tiny_run / "summary.json").read_text())
    end = crumble.read_run(tiny_run)
    kept = end.analyze()["cracks"]["kept"]
    crack_by_id = np.zeros(len(kept), dtype=np.uint8)
    crack_by_id[end.particles()["id"]] = kept
    e = crumble.read_run(tiny_run, "checkpoint_end_relax.bin")
    p = e.particles(copy=True)
    m = e.measure_packing(crack=crack_by_id[p["id"]])
    for k in ("psi6_global", "psi6_local", "crystalline_fraction", "g6_decay_length", "order_powders",
              "local_free_area_mean", "local_free_area_sd", "large_hole_fraction", "crack_local_free_area_mean",
              "local_free_area_crack_rank_corr", "isostatic_coordination", "free_coordination",
              "backbone_coordination", "coordination_excess", "rattler_fraction"):
        assert k in s, k
        assert (m[k] is None and s[k] is None) or m[k] == pytest.approx(s[k], rel=1e-12), k
    assert len(m["fields"]["psi6"]) == 144
    # a hand-made hexagonal crystal of touching discs: psi_6 = 1, s = 1 - pi / (2 sqrt 3)
    i, j = np.meshgrid(np.arange(10), np.arange(8))
    x = (i + 0.5 * (j % 2)).ravel().astype(float)
    y = (np.sqrt(3) / 2 * j).ravel()
    h = crumble.measure_packing(x, y, np.full(80, 0.5), np.zeros(80), 0.0, 10.0)
    assert h["psi6_global"] == pytest.approx(1.0, abs=1e-12)
    assert h["local_free_area_mean"] == pytest.approx(1 - np.pi / (2 * np.sqrt(3)), abs=1e-12)
    assert h["crack_local_free_area_mean"] is None
    assert h["order_powders"] == 60  # the top and bottom rows' cells touch the bounds


def test_nonaffine_motion_and_modulus_on_arrays(tiny_run):
    # The whole fracture's D2_min from the relaxation's end to the fracture's end (by id):
    # the numbers of summary.json.
    s = json.loads((tiny_run / "summary.json").read_text())
    a = crumble.read_run(tiny_run, "checkpoint_end_relax.bin").particles(copy=True)
    b = crumble.read_run(tiny_run)
    pb = b.particles(copy=True)
    oa, ob = np.argsort(a["id"]), np.argsort(pb["id"])
    lx = b.box[1] - b.box[0]
    m = crumble.nonaffine_motion(a["x"][oa], a["y"][oa], pb["x"][ob], pb["y"][ob], pb["radius"][ob],
                                 (pb["group"][ob] == 0).astype(np.uint8), b.box[0], lx, lx)
    for k in ("mean", "median", "p95", "rearranging", "corr_length"):
        v = s["d2min_fracture_" + k]
        assert (m[k] is None and v is None) or m[k] == pytest.approx(v, rel=1e-12), k
    for k in ("rms", "corr_length", "zero"):  # the non-affine displacement field
        v, mine = s["nonaffine_fracture_" + k], m["u_" + k]
        assert (v is None and (mine is None or math.isinf(mine))) or mine == pytest.approx(v, rel=1e-12), k
    assert s["nonaffine_fracture_rms"] > 0
    # A hexagonal crystal under simple shear: no non-affine motion.
    i, j = np.meshgrid(np.arange(12), np.arange(8))
    x = (i + 0.5 * (j % 2)).ravel().astype(float)
    y = (np.sqrt(3) / 2 * j).ravel()
    x1 = np.mod(x + 0.1 * y, 12.0)
    h = crumble.nonaffine_motion(x, y, x1, y, np.full(96, 0.5), np.ones(96, dtype=np.uint8), 0.0, 12.0, 12.0)
    assert h["powders"] == 96 and h["mean"] < 1e-24 and h["rearranging"] == 0.0
    # A line of slope 4e5 over the first 0.005 of strain, then flat.
    g = np.linspace(0, 0.01, 101)
    f = np.where(g <= 0.005 + 1e-12, 4e5 * g, 2e3)
    fit = crumble.initial_modulus(g, f, 0.005 + 1e-12)
    assert fit["points"] == 51 and fit["modulus"] == pytest.approx(4e5, rel=1e-9)


def test_box_count_equals_crumble_boxcount(tmp_path):
    rng = np.random.default_rng(4)
    t = rng.uniform(0, 1, 400)
    x, y = t, 0.3 + 0.2 * np.sin(7 * t) + 0.01 * rng.uniform(size=400)
    r = np.full(400, 0.004)
    for radius, extra, dom in [(None, [], None), (r, [], None),
                               (r, ["--domain", "0,1,0,1", "--periodic-x"], (0, 1, 0, 1))]:
        csv = tmp_path / "pts.csv"
        cols = [x, y] if radius is None else [x, y, radius]
        np.savetxt(csv, np.column_stack(cols), delimiter=",", fmt="%.17g",
                   header="x,y" if radius is None else "x,y,radius", comments="")
        cli = run_crumble(["boxcount", str(csv), *extra])
        assert cli.returncode == 0, cli.stderr
        j = json.loads(cli.stdout)
        py = crumble.box_count(x, y, radius, domain=dom, periodic_x=bool(extra))
        assert float(f"{py['fractal_dimension']:.10g}") == j["fractal_dimension"]
        assert float(f"{py['r2']:.10g}") == j["r2"]
        assert py["counts"].tolist() == j["counts"] and py["columns"].tolist() == j["columns"]
        assert 0.9 < py["fractal_dimension"] < 1.3  # a curve


def test_cracks_fragments_and_breakpoint_on_hand_made_data():
    # a chain 10-11-12-13 losing 11-12: 11 and 12 are crack powders; min_cluster 2 keeps them
    ids = [10, 11, 12, 13]
    ini = [[10, 11], [11, 12], [12, 13]]
    c = crumble.find_cracks(ids, ini, [[10, 11], [12, 13]], threshold=1, min_cluster=2)
    assert c["lost"].tolist() == [0, 1, 1, 0] and c["kept"].tolist() == [0, 1, 1, 0]
    assert c["n_kept"] == 2 and c["cluster_sizes"].tolist() == [2]
    assert crumble.find_cracks(ids, ini, [[10, 11], [12, 13]], min_cluster=3)["n_kept"] == 0
    with pytest.raises(ValueError, match="99"):
        crumble.find_cracks(ids, [[10, 99]], [])
    labels, sizes = crumble.find_fragments([7, 8, 9, 10, 11], [[7, 8], [10, 11], [11, 9]])
    assert labels.tolist() == [1, 1, 0, 0, 0] and sizes.tolist() == [3, 2]  # largest first
    with pytest.raises(ValueError, match="unknown powder id 12"):
        crumble.find_fragments([7, 8], [[7, 12]])
    # y = 1 + 0.5 x up to x = 2, then slope 3: the breakpoint is found exactly
    xs = np.array([0, 0.5, 1, 1.5, 2, 2.5, 3, 4])
    ys = np.where(xs <= 2, 1 + 0.5 * xs, 2 + 3 * (xs - 2))
    f = crumble.fit_breakpoint(xs, ys)
    assert f["breakpoint"] == pytest.approx(2.0, abs=1e-12)
    assert f["slope_left"] == pytest.approx(0.5) and f["slope_right"] == pytest.approx(3.0)
    assert f["sse"] == pytest.approx(0.0, abs=1e-20)
    assert crumble.fit_line([0, 1, 2], [1, 3, 5])["slope"] == pytest.approx(2.0)
    # sudden or gradual: three seeds per x of that kink with a small fixed noise
    xr = np.repeat(xs, 3)
    yr = np.where(xr <= 2, 1 + 0.5 * xr, 2 + 3 * (xr - 2)) + 0.01 * np.sin(7.3 * np.arange(xr.size))
    k = crumble.kink_or_smooth(xr, yr, bootstrap=100)
    assert k["breakpoint"] == pytest.approx(2.0, abs=0.05) and k["delta_aicc"] > 10
    assert k["kink_share"] > 0.95 and k["n"] == 24
    q = crumble.kink_or_smooth(xr, 1 + 0.1 * xr ** 2 + 0.01 * np.sin(7.3 * np.arange(xr.size)))
    assert q["delta_aicc"] < 0 and q["smooth_degree"] == 2 and "kink_share" not in q
    with pytest.raises(ValueError, match="9 points"):
        crumble.kink_or_smooth(xs, ys)


def test_resume_after_a_stage_and_refusing_a_used_directory(tmp_path, tiny_run):
    out = tmp_path / "run"
    x = crumble.Experiment(crumble.load(_case(tmp_path)), out, threads=1)
    assert x.run_stage() == 0 and x.stage == "relax"
    del x
    with pytest.raises(crumble.ConfigError, match="exists; pass force=True"):
        crumble.Experiment(crumble.load(_case(tmp_path)), out)
    y = crumble.Experiment.resume(out, threads=1)
    assert y.stage == "relax" and y.step > 0
    assert y.run() == 0 and y.finished
    a = json.loads((out / "summary.json").read_text())
    b = json.loads((tiny_run / "summary.json").read_text())
    assert (a["steps"], a["fractal_dimension"], a["crack_powders"]) == (b["steps"], b["fractal_dimension"],
                                                                         b["crack_powders"])


def _case(d):
    p = d / "tiny.toml"
    p.write_text(TINY_CASE)
    return p
