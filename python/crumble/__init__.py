"""crumble from Python: load a case, run the staged experiment, read the state as numpy
arrays and run the analysis on arrays -- the same C++ code as the `crumble` command.

    import crumble
    case = crumble.load("examples/quick.toml")        # or crumble.from_dict({...})
    case.set("contact.chi", 2.0)                      # checked like --set
    x = crumble.Experiment(case, "runs/py", force=True)
    x.run_stage()                                     # compression
    x.run_steps(1000)                                 # a little of the relaxation
    x.run()                                           # the rest
    p = x.particles()                                 # numpy views: x, y, vx, ... (no copy)
    a = x.analyze()                                   # D_f, crack powders, ... like summary.json

Errors in a case raise crumble.ConfigError (a ValueError) naming the key.
"""
import json
import math
import os
import re

import numpy as np

from . import _crumble
from ._crumble import ConfigError, __commit__, __version__  # noqa: F401
from ._crumble import (box_count as _box_count, coordination_numbers, fit_breakpoint,  # noqa: F401
                       fit_line, free_area_fraction, initial_modulus, kink_or_smooth, measure_packing,
                       nonaffine_motion, parameter_table)

__all__ = ["ConfigError", "Params", "load", "from_dict", "Experiment", "box_count", "find_cracks",
           "find_fragments", "free_area_fraction", "coordination_numbers", "fit_breakpoint", "kink_or_smooth", "fit_line",
           "measure_packing", "nonaffine_motion", "initial_modulus", "parameter_table", "fracture_analysis",
           "read_run"]


# ---- parameters ---------------------------------------------------------------------

def _toml_value(v, key):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        f = float(v)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(e, key) for e in v) + "]"
    raise ConfigError(f"dict: '{key}' has a value of an unsupported type ({type(v).__name__})")


class Params:
    """A validated parameter set: the one table of `crumble params`, defaults filled in."""

    def __init__(self, ps, source):
        self._ps = ps
        self.source = source

    def __getitem__(self, key):
        """A global key ("contact.chi") or a stage key ("stage.0.max_strain", by index)."""
        m = re.fullmatch(r"stage\.(\d+)\.(.+)", key)
        if m:
            stages = self.stages
            k = int(m.group(1))
            if k >= len(stages) or m.group(2) not in stages[k]:
                raise KeyError(key)
            return stages[k][m.group(2)]
        return self._ps[key]

    def set(self, key, value):
        """Sets a key, checked like `--set key=value`; "stage.TYPE.key" sets every such stage."""
        self._ps.apply(f"{key}={_toml_value(value, key)}")
        return self

    @property
    def stages(self):
        return self._ps.stages()

    def values(self):
        return self._ps.values()

    def validate(self):
        """The consistency checks `crumble run` makes before starting (raises ConfigError)."""
        self._ps.validate()
        return self

    def to_toml(self):
        return self._ps.to_toml()

    def __repr__(self):
        return f"<crumble.Params from {self.source}: {len(self.stages)} stage(s)>"


def load(path):
    """Reads a case TOML file (errors name the key, file and line)."""
    return Params(_crumble.load_config(os.fspath(path)), os.fspath(path))


def _dict_to_toml(d):
    tables, stages = {}, []
    for key, value in d.items():
        if key == "stage":
            if not isinstance(value, (list, tuple)) or not all(isinstance(s, dict) for s in value):
                raise ConfigError("dict: 'stage' must be a list of dicts, one per stage (like [[stage]])")
            stages = value
        elif isinstance(value, dict):
            for k, v in value.items():
                tables.setdefault(key, {})[k] = v
        elif "." in key:  # flat dotted keys: {"sample.nx": 12}
            table, k = key.split(".", 1)
            tables.setdefault(table, {})[k] = value
        else:
            raise ConfigError(f"dict: unknown key '{key}'; use tables ({{'sample': {{...}}}}) or dotted keys")
    lines = []
    for table, kv in tables.items():
        lines.append(f"[{table}]")
        lines += [f"{json.dumps(k)} = {_toml_value(v, table + '.' + k)}" for k, v in kv.items()]
    for s in stages:
        lines.append("[[stage]]")
        lines += [f"{json.dumps(k)} = {_toml_value(v, 'stage.' + k)}" for k, v in s.items()]
    return "\n".join(lines) + "\n"


def from_dict(d, base_dir="."):
    """A case from a dict with the keys of a case file: {"sample": {"nx": 12}, "stage":
    [{"type": "compress"}, ...]} (dotted keys like "sample.nx" work too). Relative paths
    (particles.file) are taken from base_dir. Without "stage": the paper's compress, relax
    and fracture with their defaults. Errors name the key as for a file."""
    try:
        return Params(_crumble.parse_config(_dict_to_toml(d), "<dict>", os.fspath(base_dir)), "dict")
    except ConfigError as e:
        raise ConfigError(re.sub(r"<dict>:\d+(:\d+)?", "dict", str(e))) from None


# ---- analysis on arrays --------------------------------------------------------------

def _pairs(a):
    a = np.asarray(a, dtype=np.int64)
    return a.reshape(-1, 2) if a.size else np.zeros((0, 2), dtype=np.int64)


def box_count(x, y, radius=None, domain=None, periodic_x=False, **options):
    """Box-counting dimension of points (radius None) or discs, as `crumble boxcount`:
    domain (x0, x1, y0, y1) defaults to the bounding box (a zero extent padded to a
    square). options: min_size, sizes_per_octave, columns, fit_max_fraction, fit_min_size.
    Returns a dict: fractal_dimension, r2, sizes, counts, columns, rows, fit_first, fit_last, ..."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    r = None if radius is None else np.ascontiguousarray(radius, dtype=np.float64)
    if domain is None:
        rr = 0.0 if r is None else r
        d = [float(np.min(x - rr)), float(np.max(x + rr)), float(np.min(y - rr)), float(np.max(y + rr))]
        w, h = d[1] - d[0], d[3] - d[2]
        if w <= 0 and h <= 0:
            raise ValueError("all points coincide: no extent to box-count over (give domain)")
        if w <= 0:
            d[0], d[1] = d[0] - 0.5 * h, d[1] + 0.5 * h
        if h <= 0:
            d[2], d[3] = d[2] - 0.5 * w, d[3] + 0.5 * w
        domain = d
    return _box_count(x, y, r, list(map(float, domain)), periodic_x, **options)


def find_fragments(ids, contacts):
    """The pieces of a contact network: (label per powder, sizes largest first); ids[i]
    names powder i, contacts are (k, 2) ids; a powder touching nothing is a piece of one."""
    return _crumble.find_fragments(np.ascontiguousarray(ids, dtype=np.int64), _pairs(contacts))


def find_cracks(ids, initial, final, threshold=1, min_cluster=7):
    """Crack powders (lost >= threshold initial contacts) and their clusters in the initial
    network, clusters below min_cluster dropped. ids[i] names powder i; contacts are (k, 2)
    arrays of ids. Returns per-powder arrays lost, crack, kept, cluster and the counts."""
    return _crumble.find_cracks(np.ascontiguousarray(ids, dtype=np.int64), _pairs(initial), _pairs(final),
                                threshold, min_cluster)


def _broken_count(initial, final):
    fin = {tuple(p) for p in _pairs(final).tolist()}
    return sum(1 for p in _pairs(initial).tolist() if tuple(p) not in fin)


def fracture_analysis(particles, box, initial, final, layer, lost_contacts=1, min_cluster=7):
    """The crack analysis of a run (section 4) on arrays, step by step as `crumble run`
    does it: crack powders and clusters, D_f of the kept crack powders as discs (periodic
    in x, smallest box one mean diameter), fragments of the unbroken network (initial
    contacts still touching, and the layers). particles: the
    dict of Experiment.particles(); box: (xlo, xhi, ...); initial/final/layer: (k, 2) ids."""
    p = particles
    ids, x, y, r = p["id"], p["x"], p["y"], p["radius"]
    n = len(ids)
    lay = _pairs(layer)
    ini = np.concatenate([_pairs(initial), lay])
    fin = np.concatenate([_pairs(final), lay])
    cr = find_cracks(ids, ini, fin, lost_contacts, min_cluster)
    out = {"initial_contacts": len(_pairs(initial)), "broken_contacts": _broken_count(initial, final),
           "crack_powders": int(cr["n_kept"]), "crack_clusters": len(cr["cluster_sizes"]),
           "crack_powders_before_cut": int(cr["n_crack"]), "dropped_clusters": int(cr["n_dropped_clusters"]),
           "cracks": cr}
    xlo, xhi = box[0], box[1]
    lx = xhi - xlo
    domain = [xlo, xhi, float(np.min(y - r)), float(np.max(y + r))]
    kept = cr["kept"].astype(bool)
    out["fractal_dimension"] = out["fractal_fit_r2"] = None
    if kept.sum() >= 2:
        xk = x[kept] - lx * np.floor((x[kept] - xlo) / lx)
        xk = np.where(xk >= xlo + lx, xk - lx, xk)
        mean_d = 2.0 * sum(r.tolist()) / n  # summed in order, as the C++ side does
        bc = box_count(xk, y[kept], r[kept], domain, periodic_x=True, min_size=mean_d)
        out.update(fractal_dimension=bc["fractal_dimension"], fractal_fit_r2=bc["r2"], box_sizes=bc["sizes"],
                   box_counts=bc["counts"], boxes=bc)
    # fragments: pieces held together by the contacts that never broke (initial and still
    # touching) and those inside the layers, as run_analysis counts them
    finset = {tuple(q) for q in _pairs(final).tolist()}
    unbroken = [q for q in _pairs(initial).tolist() if tuple(q) in finset] + lay.tolist()
    labels, sizes = find_fragments(ids, unbroken)
    out.update(fragments=len(sizes), fragments_min_cluster=int(np.sum(sizes >= min_cluster)),
               largest_fragment_fraction=float(sizes[0]) / n if len(sizes) else 0.0,
               second_fragment_fraction=float(sizes[1]) / n if len(sizes) > 1 else 0.0,
               fragment_labels=labels, fragment_sizes=sizes)
    return out


# ---- the experiment -----------------------------------------------------------------

class Experiment:
    """The staged experiment of a case in its run directory (what `crumble run` does).

    Experiment(params, out_dir, force=False, quiet=True, threads=None): a fresh run
    (validated like `crumble run`; out_dir must be empty unless force). quiet=False
    echoes the log; the per-stage progress bar goes to stderr either way.
    Experiment.resume(out_dir) continues a run from its checkpoint; read_run(dir) opens a
    finished one."""

    def __init__(self, params, out_dir, force=False, quiet=True, threads=None, _mode="new", _checkpoint=""):
        if isinstance(params, (str, os.PathLike)):
            params = load(params)
        elif isinstance(params, dict):
            params = from_dict(params)
        self.params = params
        self._x = _crumble.Experiment(params._ps, os.fspath(out_dir), force, quiet, threads or 0, _mode, _checkpoint)

    @classmethod
    def resume(cls, out_dir, quiet=True, threads=None):
        return cls(load(os.path.join(out_dir, "config.toml")), out_dir, quiet=quiet, threads=threads, _mode="resume")

    # running
    def run(self, progress=None, every=10000):
        """Runs every remaining stage. progress: None (the stage progress bar on stderr), or
        a callable progress(experiment) called every `every` steps (Ctrl-C is seen between
        those calls; without a callback only when the run returns). Returns 0, or 1 after a
        blow-up (logged)."""
        if progress is None:
            return self._x.run(-1)
        while not self.finished:
            rc = self._x.run(every)
            progress(self)
            if rc:
                return rc
        return 0

    def run_steps(self, n, progress=None, every=10000):
        """Advances n steps (across stage ends, as far as the stages go)."""
        left = int(n)
        while left > 0 and not self.finished:
            k = min(left, every) if progress else left
            rc = self._x.run(k)
            left -= k
            if progress:
                progress(self)
            if rc:
                return rc
        return 0

    def run_stage(self, progress=None, every=10000):
        """Runs the current stage to its end criterion (and writes its end files)."""
        k = self.stage_index
        while not self.finished and self.stage_index == k:
            rc = self._x.run(every if progress else -1, True)
            if progress:
                progress(self)
            if rc:
                return rc
        return 0

    # where it is
    @property
    def finished(self):
        return self._x.finished

    @property
    def stage_index(self):
        return self._x.stage_index

    @property
    def stage(self):
        """Type of the current stage ("compress", ...), None when finished."""
        st = self.params.stages
        return None if self.finished else st[self.stage_index]["type"]

    step = property(lambda self: self._x.step, doc="steps done")
    time = property(lambda self: self._x.time, doc="simulated time [s]")
    dt = property(lambda self: self._x.dt, doc="time step [s]")
    box = property(lambda self: self._x.box, doc="(xlo, xhi, ylo, yhi, periodic_y)")
    out_dir = property(lambda self: self._x.out_dir)
    stages_done = property(lambda self: self._x.stages_done)

    # state
    def particles(self, copy=False):
        """Per-powder arrays (by slot): x, y, vx, vy, omega, fx, fy, torque, radius, mass,
        group (0 free, 1 black/fixed, 2 gray/rigid), id. copy=False: read-only views of the
        engine's memory, valid until the experiment advances; copy=True: copies."""
        return self._x.particles(copy)

    def positions(self):
        p = self._x.particles(False)
        return np.column_stack([p["x"], p["y"]])

    def velocities(self):
        p = self._x.particles(False)
        return np.column_stack([p["vx"], p["vy"]])

    def contacts(self, copy=False):
        """The pair list with its history: i, j (slots), image_x/y, k_hertz, pull_off, ds
        (tangential spring), dmax (largest overlap), fx, fy (force on i), fs, touching."""
        return self._x.contacts(copy)

    def touching_pairs(self):
        return self._x.touching_pairs()

    def initial_contacts(self):
        return self._x.initial_contacts()

    def layer_contacts(self):
        return self._x.layer_contacts()

    def analyze(self, lost_contacts=None, min_cluster=None):
        """fracture_analysis() of the present state against the contacts at the start of the
        fracture stage; thresholds default to the run's analysis.* parameters."""
        lc = self.params["analysis.lost_contacts"] if lost_contacts is None else lost_contacts
        mc = self.params["analysis.min_cluster"] if min_cluster is None else min_cluster
        out = fracture_analysis(self.particles(copy=True), self.box, self.initial_contacts(), self.touching_pairs(),
                                self.layer_contacts(), lc, mc)
        out["free_area_fraction"] = self._x.free_area_fraction if self._x.free_area_fraction >= 0 else None
        return out

    def measure_packing(self, crack=None):
        """measure_packing() of the present state (psi_6 order, local free area, coordination
        and rattlers, as summary.json has them for the packing at the start of fracture: open
        a run with read_run(DIR, "checkpoint_end_relax.bin") for that one); crack: a flag per
        slot. z_iso follows material.mu (frictional when > 0)."""
        p = self.particles(copy=True)
        b = self.box
        return measure_packing(p["x"], p["y"], p["radius"], p["group"], b[0], b[1], crack,
                               self.params["analysis.crystal_psi6"], self.params["analysis.large_hole"],
                               self.params["analysis.g6_range"], self.params["material.mu"] > 0,
                               self.params["analysis.rattler_contacts"])


def read_run(run_dir, checkpoint="checkpoint_end_fracture.bin"):
    """Opens a finished run directory at one of its checkpoints (state and analysis;
    nothing is written). Its summary.json is in .summary (None if absent)."""
    x = Experiment(load(os.path.join(run_dir, "config.toml")), run_dir, quiet=True, _mode="load",
                   _checkpoint=checkpoint)
    path = os.path.join(run_dir, "summary.json")
    x.summary = json.load(open(path)) if os.path.exists(path) else None
    return x
