# Shared fixtures: the crumble binary (CRUMBLE_BINARY, set by ctest) and tiny runs made
# with it, one per session.
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CRUMBLE = os.environ.get("CRUMBLE_BINARY", str(ROOT / "build" / "release" / "crumble"))

# 12 x 12 powders, short stages (about a second): 13 contacts break, one crack cluster.
TINY_CASE = """
[sample]
nx = 12
ny = 12
delta = 1.0
seed = 3
[contact]
chi = 1.0
branch = "unloading"
[[stage]]
type = "compress"
settle = "none"  # the settle has tests of its own (compress_test.cpp); here it would double the stage
check_every = 500
[[stage]]
type = "relax"
cycles = 0.25
[[stage]]
type = "fracture"
max_strain = 0.15
[output]
timeseries_every = 100
snapshot_interval = 2.0e-4
"""


def write_table(path, keys, rows):
    """A CSV file with a header row (a synthetic sweep.csv for the report tools' tests)."""
    import csv
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        w.writerows(rows)


# breakpoints.csv with the measure columns (as `crumble sweep` writes it): S_f's row and
# D_f's, a smooth S_f and a sudden D_f at chi 1.
SHAPE_BREAKPOINTS = (
    "chi,delta_g,slope_left,slope_right,rms,points,y_break,delta_g_boot_mean,delta_g_boot_sd,delta_g_p16,"
    "delta_g_p84,boot_samples,measure,delta_aicc,smooth_degree,kink_share,kink_breakpoint,kink_breakpoint_sd\n"
    "1,0.98,0.0001,0.009,0.001,10,0.1,1.05,0.2,0.8,1.3,1000,free_area_fraction,-1.5,2,0.3,0.9,0.4\n"
    "1,1.1,0.01,0.3,0.05,10,1.2,1.1,0.1,1,1.25,1000,fractal_dimension,6.25,3,0.91,1.05,0.12\n")


def run_crumble(args, **kw):
    """Runs `crumble ARGS`; returns the CompletedProcess (stdout and stderr as text)."""
    return subprocess.run([CRUMBLE, *args], capture_output=True, text=True, **kw)


def make_run(directory, extra=()):
    directory.mkdir(parents=True, exist_ok=True)
    case = directory / "tiny.toml"
    case.write_text(TINY_CASE)
    out = directory / "run"
    r = run_crumble(["run", str(case), "--out", str(out), "--force", "--threads", "1", *extra])
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("tiny"))


@pytest.fixture(scope="session")
def tiny_run_ascii(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("tiny_ascii"), ["--set", "output.vtu_format=ascii"])


def read_dump(path):
    """Our own plain parse of a LAMMPS text dump: (step, box lines, column names, rows)."""
    lines = pathlib.Path(path).read_text().splitlines()
    step = int(lines[1])
    n = int(lines[3])
    bounds = lines[4].split()[3:]
    box = [tuple(float(v) for v in lines[k].split()) for k in (5, 6, 7)]
    names = lines[8].split()[2:]
    rows = [[float(v) for v in line.split()] for line in lines[9:9 + n]]
    assert len(rows) == n
    return step, bounds, box, names, rows
