// _crumble: the library's public API for Python (pybind11). The Python package
// (crumble/__init__.py) adds the conveniences on top; see README "Python".
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "analysis/box_count.hpp"
#include "analysis/breakpoint.hpp"
#include "analysis/kink_or_smooth.hpp"
#include "analysis/cracks.hpp"
#include "analysis/fragments.hpp"
#include "analysis/free_area.hpp"
#include "analysis/layer_contacts.hpp"
#include "analysis/line_fit.hpp"
#include "analysis/nonaffine.hpp"
#include "analysis/packing_measures.hpp"
#include "analysis/rigidity.hpp"
#include "app/commands.hpp"
#include "core/version.hpp"
#include "io/config.hpp"
#include "io/run_lock.hpp"
#include "protocol/experiment.hpp"
#include "protocol/validate.hpp"

namespace py = pybind11;
using namespace crumble;
namespace fs = std::filesystem;

namespace {

// ---- arrays -----------------------------------------------------------------
// A read-only numpy view of v, kept alive by owner (no copy).
template <class T>
py::array view(const std::vector<T>& v, py::handle owner) {
  py::array a(py::dtype::of<T>(), {v.size()}, {sizeof(T)}, v.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}
template <class T>
py::array copy(const std::vector<T>& v) {
  return py::array_t<T>(v.size(), v.data());
}
template <class T>
py::array array_of(const std::vector<T>& v, py::handle owner, bool do_copy) {
  return do_copy ? copy(v) : view(v, owner);
}

using DoubleIn = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IdIn = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

std::span<const double> span_of(const DoubleIn& a) { return {a.data(), static_cast<std::size_t>(a.size())}; }

// (k, 2) integer array -> contact pairs.
std::vector<ContactPair> pairs_of(const IdIn& a, const char* what) {
  if (a.size() == 0) return {};
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw py::value_error(fmt::format("{}: need an array of shape (k, 2) of powder ids or indices", what));
  std::vector<ContactPair> out(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = {a.at(k, 0), a.at(k, 1)};
  return out;
}

py::array pairs_array(const std::vector<std::pair<std::int64_t, std::int64_t>>& v) {
  py::array_t<std::int64_t> a({v.size(), std::size_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < v.size(); ++k) m(k, 0) = v[k].first, m(k, 1) = v[k].second;
  return a;
}

// ---- parameters -------------------------------------------------------------
py::object value_of(const ParamValue& v) {
  return std::visit([](const auto& x) -> py::object { return py::cast(x); }, v);
}

py::dict values_dict(const std::map<std::string, ParamValue>& m) {
  py::dict d;
  for (const auto& [k, v] : m) d[py::str(k)] = value_of(v);
  return d;
}

// ---- experiment -------------------------------------------------------------
// Owns what Experiment refers to (the parameter set and the log) at fixed addresses.
struct PyExperiment {
  std::unique_ptr<RunDirLock> lock;  // new runs and resumes: one writer per run directory (released last)
  std::unique_ptr<ParamSet> ps;
  std::unique_ptr<Log> log;
  std::unique_ptr<Experiment> x;
  std::string out;
};

std::unique_ptr<PyExperiment> make_experiment(const ParamSet& ps, const std::string& out, bool force, bool quiet,
                                              int threads, const std::string& mode, const std::string& checkpoint) {
  if (threads > 0) omp_set_num_threads(threads);
  auto h = std::make_unique<PyExperiment>();
  h->ps = std::make_unique<ParamSet>(ps);
  h->out = out;
  if (mode == "new") {
    validate_case(*h->ps);
    h->lock = std::make_unique<RunDirLock>(out);
    if (!run_dir_is_empty(out) && !force)
      throw ConfigError(fmt::format("run directory '{}' exists; pass force=True to overwrite it, or use "
                                    "crumble.resume('{}') to continue it", out, out));
    start_run_dir(*h->ps, out, force);
  } else if (mode == "resume") {
    h->lock = std::make_unique<RunDirLock>(out);
  }
  h->log = std::make_unique<Log>((fs::path(out) / "log.txt").string(), quiet);
  if (mode == "new") {
    h->log->info("crumble {} run (Python) -> {}", version_text(), out);
    h->x = std::make_unique<Experiment>(*h->ps, out, *h->log);
  } else if (mode == "resume") {
    h->x = std::make_unique<Experiment>(Experiment::resume(*h->ps, out, *h->log));
  } else {
    h->x = std::make_unique<Experiment>(Experiment::load(*h->ps, out, checkpoint, *h->log));
  }
  return h;
}

py::dict particles_dict(const Particles& p, py::handle owner, bool c) {
  py::dict d;
  d["x"] = array_of(p.x, owner, c), d["y"] = array_of(p.y, owner, c);
  d["vx"] = array_of(p.vx, owner, c), d["vy"] = array_of(p.vy, owner, c), d["omega"] = array_of(p.omega, owner, c);
  d["fx"] = array_of(p.fx, owner, c), d["fy"] = array_of(p.fy, owner, c), d["torque"] = array_of(p.torque, owner, c);
  d["radius"] = array_of(p.radius, owner, c), d["mass"] = array_of(p.mass, owner, c);
  d["group"] = array_of(p.group, owner, c), d["id"] = array_of(p.id, owner, c);
  return d;
}

py::dict contacts_dict(const ContactList& cl, py::handle owner, bool c) {
  py::dict d;
  d["i"] = array_of(cl.i, owner, c), d["j"] = array_of(cl.j, owner, c);
  d["image_x"] = array_of(cl.imx, owner, c), d["image_y"] = array_of(cl.imy, owner, c);
  d["k_hertz"] = array_of(cl.kh, owner, c), d["pull_off"] = array_of(cl.pull, owner, c);
  d["ds"] = array_of(cl.ds, owner, c), d["dmax"] = array_of(cl.dmax, owner, c);
  d["fx"] = array_of(cl.fx, owner, c), d["fy"] = array_of(cl.fy, owner, c), d["fs"] = array_of(cl.fs, owner, c);
  d["touching"] = array_of(cl.touching, owner, c);
  return d;
}

py::dict box_count_dict(const BoxCountResult& r) {
  py::dict d;
  d["fractal_dimension"] = r.fractal_dimension, d["intercept"] = r.intercept, d["r2"] = r.r2;
  d["sizes"] = copy(r.sizes), d["columns"] = copy(r.columns), d["rows"] = copy(r.rows);
  d["counts"] = copy(std::vector<std::int64_t>(r.counts.begin(), r.counts.end()));
  d["fit_first"] = r.fit_first, d["fit_last"] = r.fit_last, d["min_size"] = r.min_size;
  return d;
}

py::dict cracks_dict(const CrackResult& r) {
  py::dict d;
  d["lost"] = copy(r.lost), d["crack"] = copy(r.crack), d["kept"] = copy(r.kept), d["cluster"] = copy(r.cluster);
  d["cluster_sizes"] = copy(std::vector<std::int64_t>(r.cluster_sizes.begin(), r.cluster_sizes.end()));
  d["n_crack"] = r.n_crack, d["n_kept"] = r.n_kept;
  d["n_dropped_clusters"] = r.n_dropped_clusters, d["n_dropped_powders"] = r.n_dropped_powders;
  return d;
}

}  // namespace

PYBIND11_MODULE(_crumble, m) {
  m.doc() = "crumble: 2D DEM of adhesive powders (C++ core); use the `crumble` package";
  m.attr("__version__") = CRUMBLE_VERSION;
  m.attr("__commit__") = build_commit();
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);

  // ---- parameters
  m.def("load_config", &load_config, py::arg("path"), "Reads and validates a case TOML file (defaults filled in).");
  m.def("parse_config", &parse_config, py::arg("text"), py::arg("source"), py::arg("base_dir"),
        "The same from TOML text; `source` names it in errors, relative paths are taken from base_dir.");
  m.def("parameter_table", [] {
    py::list l;
    for (const auto& s : parameter_table()) {
      py::dict d;
      d["key"] = s.key, d["unit"] = s.unit, d["default"] = s.def, d["help"] = s.help;
      d["lo"] = s.lo, d["hi"] = s.hi, d["choices"] = s.choices;
      l.append(d);
    }
    return l;
  });
  py::class_<ParamSet>(m, "ParamSet")
      .def("values", [](const ParamSet& ps) { return values_dict(ps.values); }, "Global keys -> values (defaults in).")
      .def("stages",
           [](const ParamSet& ps) {
             py::list l;
             for (const auto& s : ps.stages) {
               py::dict d = values_dict(s.values);
               d["type"] = s.type;
               l.append(d);
             }
             return l;
           },
           "One dict per [[stage]], with its type and every key (defaults in).")
      .def("__getitem__",
           [](const ParamSet& ps, const std::string& k) {
             const auto it = ps.values.find(k);
             if (it == ps.values.end()) throw py::key_error(k);
             return value_of(it->second);
           })
      .def("apply", &apply_override, py::arg("assignment"),
           "Applies 'key=value' (value in TOML syntax), checked like --set; stage.TYPE.key sets every such stage.")
      .def("validate", &validate_case, "The consistency checks `crumble run` makes before starting.")
      .def("to_toml", &to_toml, "The resolved set as TOML, commented with units and meanings.")
      .def_readonly("base_dir", &ParamSet::base_dir);

  // ---- experiment
  py::class_<PyExperiment>(m, "Experiment")
      .def(py::init(&make_experiment), py::arg("params"), py::arg("out_dir"), py::arg("force") = false,
           py::arg("quiet") = false, py::arg("threads") = 0, py::arg("mode") = "new", py::arg("checkpoint") = "")
      .def(
          "run",
          [](PyExperiment& h, std::int64_t max_steps, bool one_stage) {
            py::gil_scoped_release unlocked;
            return h.x->run(max_steps, one_stage);
          },
          py::arg("max_steps") = -1, py::arg("one_stage") = false,
          "Runs the remaining stages, at most max_steps steps (>= 0), or up to the end of the current stage "
          "(one_stage). Returns 0, or 1 after a blow-up (logged).")
      .def_property_readonly("finished", [](const PyExperiment& h) { return h.x->finished(); })
      .def_property_readonly("out_dir", [](const PyExperiment& h) { return h.out; })
      .def_property_readonly("stage_index", [](const PyExperiment& h) { return h.x->state().stage; })
      .def_property_readonly("stage_step", [](const PyExperiment& h) { return h.x->state().stage_step; })
      .def_property_readonly("stage_total", [](const PyExperiment& h) { return h.x->state().stage_total; })
      .def_property_readonly("stages_done",
                             [](const PyExperiment& h) {
                               py::list l;
                               for (const auto& r : h.x->state().done) {
                                 py::dict d;
                                 d["type"] = r.type, d["steps"] = r.steps, d["sim_time"] = r.sim_time;
                                 d["wall_seconds"] = r.wall_seconds, d["end"] = r.end_reason;
                                 l.append(d);
                               }
                               return l;
                             })
      .def_property_readonly("free_area_fraction", [](const PyExperiment& h) { return h.x->state().free_area; })
      .def_property_readonly("step", [](PyExperiment& h) { return h.x->engine().step_count; })
      .def_property_readonly("time", [](PyExperiment& h) { return h.x->engine().time; })
      .def_property_readonly("dt", [](PyExperiment& h) { return h.x->engine().set.dt; })
      .def_property_readonly("box",
                             [](PyExperiment& h) {
                               const Box& b = h.x->engine().box;
                               return py::make_tuple(b.xlo, b.xhi, b.ylo, b.yhi, b.periodic_y);
                             })
      .def_property_readonly("gray_displacement",
                             [](PyExperiment& h) {
                               const auto& r = h.x->engine().rigid;
                               return py::make_tuple(r.x_disp, r.y_disp);
                             })
      .def(
          "particles",
          [](py::object self, bool c) {
            return particles_dict(self.cast<PyExperiment&>().x->engine().p, self, c);
          },
          py::arg("copy") = false,
          "Per-powder arrays by slot. copy=False: read-only views of the engine's memory, valid until the "
          "experiment advances (the engine re-sorts powders); copy=True: copies.")
      .def(
          "contacts",
          [](py::object self, bool c) {
            return contacts_dict(self.cast<PyExperiment&>().x->engine().contacts(), self, c);
          },
          py::arg("copy") = false,
          "The pair list (candidate pairs within a_i + a_j + skin) with its history (ds, dmax) and last forces; "
          "i, j are slots. Views or copies as for particles().")
      .def("touching_pairs", [](PyExperiment& h) { return pairs_array(h.x->engine().touching_pairs()); },
           "(k, 2) ids of the pairs touching now, (lo, hi), sorted.")
      .def("initial_contacts", [](PyExperiment& h) { return pairs_array(h.x->state().initial); },
           "(k, 2) ids of the contacts at the start of the fracture stage (empty before it).")
      .def("layer_contacts",
           [](PyExperiment& h) { return pairs_array(layer_contacts(h.x->engine().p, h.x->engine().box)); },
           "(k, 2) ids of touching pairs inside the black or inside the gray layer (not in the engine's list).");

  // ---- analysis on arrays
  m.def(
      "box_count",
      [](DoubleIn x, DoubleIn y, std::optional<DoubleIn> radius, std::array<double, 4> domain, bool periodic_x,
         double min_size, int sizes_per_octave, std::vector<int> columns, double fit_max_fraction,
         double fit_min_size) {
        BoxCountOptions o;
        o.periodic_x = periodic_x, o.min_size = min_size, o.sizes_per_octave = sizes_per_octave;
        o.columns = std::move(columns), o.fit_max_fraction = fit_max_fraction, o.fit_min_size = fit_min_size;
        const Domain d{domain[0], domain[1], domain[2], domain[3]};
        std::span<const double> r;
        if (radius) r = span_of(*radius);
        return box_count_dict(box_count(span_of(x), span_of(y), r, d, o));
      },
      py::arg("x"), py::arg("y"), py::arg("radius"), py::arg("domain"), py::arg("periodic_x") = false,
      py::arg("min_size") = 0.0, py::arg("sizes_per_octave") = 4, py::arg("columns") = std::vector<int>{},
      py::arg("fit_max_fraction") = 0.5, py::arg("fit_min_size") = 0.0);
  m.def(
      "find_cracks",
      [](IdIn ids, IdIn initial, IdIn final_contacts, int threshold, int min_cluster) {
        const auto ini = pairs_of(initial, "initial"), fin = pairs_of(final_contacts, "final");
        return cracks_dict(find_cracks(std::span<const std::int64_t>(ids.data(), static_cast<std::size_t>(ids.size())),
                                       ini, fin, CrackOptions{threshold, min_cluster}));
      },
      py::arg("ids"), py::arg("initial"), py::arg("final"), py::arg("threshold") = 1, py::arg("min_cluster") = 7);
  m.def(
      "find_fragments",
      [](IdIn ids, IdIn contacts) {
        const auto c = pairs_of(contacts, "contacts");
        const FragmentResult f =
            find_fragments(std::span<const std::int64_t>(ids.data(), static_cast<std::size_t>(ids.size())), c);
        return py::make_tuple(copy(f.label), copy(std::vector<std::int64_t>(f.sizes.begin(), f.sizes.end())));
      },
      py::arg("ids"), py::arg("contacts"),
      "Pieces of a contact network: (label per powder, sizes largest first); contacts name ids.");
  m.def("free_area_fraction", [](DoubleIn r, double area) { return free_area_fraction(span_of(r), area); },
        py::arg("radius"), py::arg("area"));
  m.def(
      "coordination_numbers",
      [](std::size_t n, IdIn c) { return copy(coordination_numbers(n, pairs_of(c, "contacts"))); }, py::arg("n"),
      py::arg("contacts"));
  m.def(
      "measure_packing",
      [](DoubleIn x, DoubleIn y, DoubleIn radius,
         py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> group, double xlo, double xhi,
         std::optional<py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>> crack, double crystal_psi6,
         double large_hole, double g6_range, bool frictional, int rattler_contacts) {
        const std::size_t n = static_cast<std::size_t>(x.size());
        if (static_cast<std::size_t>(y.size()) != n || static_cast<std::size_t>(radius.size()) != n ||
            static_cast<std::size_t>(group.size()) != n || (crack && static_cast<std::size_t>(crack->size()) != n))
          throw py::value_error("measure_packing: x, y, radius, group (and crack) need one value per powder");
        std::span<const std::uint8_t> c;
        if (crack) c = {crack->data(), n};
        const Packing pk{span_of(x), span_of(y), span_of(radius), {group.data(), n}, c, xlo, xhi};
        PackingOptions o;
        o.crystal_psi6 = crystal_psi6, o.large_hole = large_hole, o.g6_range = g6_range;
        o.frictional = frictional, o.rattler_contacts = rattler_contacts;
        const PackingReport r = measure_packing(pk, o);
        py::dict d, f;
        for (const auto& [k, v] : r.scalars) d[k.c_str()] = std::isfinite(v) ? py::object(py::float_(v)) : py::none();
        for (const auto& [k, v] : r.fields) f[k.c_str()] = copy(v);
        d["fields"] = f;
        return d;
      },
      py::arg("x"), py::arg("y"), py::arg("radius"), py::arg("group"), py::arg("xlo"), py::arg("xhi"),
      py::arg("crack") = py::none(), py::arg("crystal_psi6") = 0.7, py::arg("large_hole") = 0.2,
      py::arg("g6_range") = 20.0, py::arg("frictional") = true, py::arg("rattler_contacts") = 2,
      "The packing measures of summary.json (psi_6 order, local free area, coordination against the isostatic "
      "value and rattlers) on arrays, periodic in x over [xlo, xhi), closed at the lowest and highest powder edge; "
      "crack: a flag per powder (the crack keys are None without it); frictional: z_iso = 3, else 4; 'fields': "
      "the per-powder values (psi6, psi6_angle, local_free_area, cell_area, contacts, tessellation_edge).");
  m.def(
      "nonaffine_motion",
      [](DoubleIn x0, DoubleIn y0, DoubleIn x1, DoubleIn y1, DoubleIn radius,
         py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> include, double xlo, double lx0,
         double lx1, double cutoff, double threshold, double range) {
        const std::size_t n = static_cast<std::size_t>(x0.size());
        if (static_cast<std::size_t>(include.size()) != n)
          throw py::value_error("nonaffine_motion: one include flag per powder");
        NonaffineOptions o;
        o.cutoff = cutoff, o.threshold = threshold, o.range = range;
        const NonaffineResult r = nonaffine_motion(
            {span_of(x0), span_of(y0), span_of(x1), span_of(y1), span_of(radius), {include.data(), n}, xlo, lx0, lx1},
            o);
        auto num = [](double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::none(); };
        py::dict d;
        d["powders"] = r.powders;
        d["mean"] = num(r.mean), d["median"] = num(r.median), d["p95"] = num(r.p95);
        d["rearranging"] = num(r.rearranging), d["corr_length"] = num(r.correlation_length);
        d["u_rms"] = num(r.u_rms), d["u_corr_length"] = num(r.u_corr_length);
        d["u_zero"] = std::isnan(r.u_zero) ? py::object(py::none()) : py::object(py::float_(r.u_zero));
        d["d2min"] = copy(r.d2min);
        return d;
      },
      py::arg("x0"), py::arg("y0"), py::arg("x1"), py::arg("y1"), py::arg("radius"), py::arg("include"),
      py::arg("xlo"), py::arg("lx0"), py::arg("lx1"), py::arg("cutoff") = 2.5, py::arg("threshold") = 0.01,
      py::arg("range") = 20.0,
      "D2_min (Falk and Langer 1998) of the included powders from state 0 to state 1 (the same powders in the same "
      "order; periodic in x with widths lx0, lx1): per neighbour, in mean diameters squared, neighbours within "
      "cutoff mean diameters at state 0; mean, median, p95, rearranging share (above threshold), corr_length (in "
      "mean diameters, None when it does not decay) and d2min per powder (NaN: not measured), as summary.json's "
      "d2min_* keys.");
  m.def(
      "initial_modulus",
      [](DoubleIn strain, DoubleIn stress, double window) {
        const ModulusFit f = initial_modulus(span_of(strain), span_of(stress), window);
        py::dict d;
        d["modulus"] = std::isfinite(f.modulus) ? py::object(py::float_(f.modulus)) : py::none();
        d["r2"] = std::isfinite(f.r2) ? py::object(py::float_(f.r2)) : py::none();
        d["points"] = f.points;
        return d;
      },
      py::arg("strain"), py::arg("stress"), py::arg("window") = 0.005,
      "The initial slope of stress against strain over `window` of strain from the first point (the first rising "
      "stretch), as summary.json's shear_modulus_* (stress: shear force per width); None with fewer than 3 "
      "points.");
  m.def(
      "fit_breakpoint",
      [](DoubleIn x, DoubleIn y, int min_side) {
        const BreakpointFit f = fit_breakpoint(span_of(x), span_of(y), BreakpointOptions{min_side});
        py::dict d;
        d["breakpoint"] = f.breakpoint, d["y_break"] = f.y_break, d["slope_left"] = f.slope_left;
        d["slope_right"] = f.slope_right, d["intercept"] = f.intercept, d["sse"] = f.sse, d["rms"] = f.rms;
        return d;
      },
      py::arg("x"), py::arg("y"), py::arg("min_side") = 2);
  m.def(
      "kink_or_smooth",
      [](DoubleIn x, DoubleIn y, int boot, std::uint64_t seed) {
        const KinkOrSmooth k = kink_or_smooth(span_of(x), span_of(y));
        py::dict d;
        d["breakpoint"] = k.kink.breakpoint, d["slope_left"] = k.kink.slope_left;
        d["slope_right"] = k.kink.slope_right, d["kink_aicc"] = k.kink_aicc, d["smooth_degree"] = k.smooth_degree;
        d["smooth_aicc"] = k.smooth_aicc, d["delta_aicc"] = k.delta_aicc, d["n"] = k.n;
        if (boot > 0) {
          std::map<double, std::vector<double>> by;
          const auto xs = span_of(x), ys = span_of(y);
          for (std::size_t i = 0; i < xs.size(); ++i) by[xs[i]].push_back(ys[i]);
          const KinkBootstrap b = bootstrap_kink(by, boot, seed);
          d["kink_share"] = b.kink_share, d["breakpoint_sd"] = b.breakpoint_sd;
          d["breakpoint_p16"] = b.breakpoint_p16, d["breakpoint_p84"] = b.breakpoint_p84;
        }
        return d;
      },
      py::arg("x"), py::arg("y"), py::arg("bootstrap") = 0, py::arg("seed") = 12345,
      "Sudden or gradual: every seed's value y against Delta x, the two-segment fit against the best "
      "polynomial of degree 1-3 by AICc (delta_aicc > 0 favours the kink); with bootstrap > 0, resamples of "
      "each x's values give kink_share and the breakpoint's spread.");
  m.def(
      "fit_line",
      [](DoubleIn x, DoubleIn y) {
        const LineFit f = fit_line(span_of(x), span_of(y));
        py::dict d;
        d["slope"] = f.slope, d["intercept"] = f.intercept, d["r2"] = f.r2, d["sse"] = f.sse;
        return d;
      },
      py::arg("x"), py::arg("y"));
}
