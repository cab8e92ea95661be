#include "core/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

namespace crumble {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

ParamSpec real(std::string key, std::string unit, std::string def, double lo, double hi, std::string help,
               bool lo_open = false) {
  return {std::move(key), ParamKind::Real, std::move(unit), std::move(def), lo, hi, {}, std::move(help), lo_open};
}
ParamSpec integer(std::string key, std::string unit, std::string def, double lo, double hi, std::string help) {
  return {std::move(key), ParamKind::Integer, std::move(unit), std::move(def), lo, hi, {}, std::move(help)};
}
ParamSpec flag(std::string key, std::string def, std::string help) {
  return {std::move(key), ParamKind::Bool, "-", std::move(def), -inf, inf, {}, std::move(help)};
}
ParamSpec text(std::string key, std::string def, std::string help) {
  return {std::move(key), ParamKind::Text, "-", std::move(def), -inf, inf, {}, std::move(help)};
}
ParamSpec choice(std::string key, std::string def, std::vector<std::string> ch, std::string help) {
  return {std::move(key), ParamKind::Choice, "-", std::move(def), -inf, inf, std::move(ch), std::move(help)};
}

std::vector<ParamSpec> make_table() {
  std::vector<ParamSpec> t = {
      // particles from a file (hand-made cases)
      text("particles.file", "\"\"", "CSV with header x,y,radius,vx,vy,omega[,group], relative to the case file"),
      // the paper's sample (section 3): a grid of powders with Gaussian radii
      integer("sample.nx", "-", "0", 0, 1e6, "powders per grid row (0: use particles.file instead)"),
      integer("sample.ny", "-", "0", 0, 1e6, "grid rows"),
      real("sample.a0", "m", "1.0e-4", 0.0, 1.0, "mean radius a0 (Table 1)", true),
      real("sample.delta", "%", "0.0", 0.0, 30.0, "width of the radius distribution: Delta = 100 sigma / a0"),
      real("sample.truncation", "sigma", "3.0", 0.5, 10.0, "radii drawn again beyond this many sigma"),
      integer("sample.seed", "-", "1", 0, 9.0e18, "random seed (radii, jitter)"),
      real("sample.spacing", "-", "1.1", 1.0, 10.0, "grid pitch over the largest possible diameter (> 1: no contacts)",
           true),
      choice("sample.lattice", "\"hex\"", {"square", "hex", "random"},
             "initial grid: hexagonal (odd rows shifted half a pitch; docs/fidelity.md) or square; random: the "
             "hexagonal grid's count and box, placed at random from sample.seed; no contacts in any"),
      real("sample.jitter", "-", "0.02", 0.0, 0.45, "random x,y offset, fraction of the pitch (breaks straight columns)"),
      real("boundary.layer", "-", "2.0", 0.0, 100.0, "black/gray layer thickness in mean diameters", true),
      flag("boundary.split_drive", "false", "diagnostic: both layers driven, black at -v/2 and gray at +v/2 (the same relative shear v; strain from the relative displacement)"),
      flag("boundary.mirror", "false", "diagnostic: turn the compressed sample upside down before the layers are picked (the black layer gets its top)"),
      // box
      {"box.x", ParamKind::Range, "m", "[0.0, 0.0]", -inf, inf, {}, "x extent [lo, hi], periodic (grid cases: computed)"},
      {"box.y", ParamKind::Range, "m", "[0.0, 0.0]", -inf, inf, {}, "y extent [lo, hi] (grid cases: computed)"},
      flag("box.y_walls", "true", "true: flat walls close the box in y; false: periodic in y"),
      // material, Table 1
      real("material.E", "Pa", "4.9e9", 0.0, inf, "Young's modulus (Table 1)", true),
      real("material.nu", "-", "0.23", 0.0, 0.5, "Poisson's ratio (Table 1)"),
      real("material.rho", "kg/m^3", "2.48e3", 0.0, inf, "density (Table 1)", true),
      real("material.mu", "-", "0.1", 0.0, 10.0, "Coulomb friction coefficient (not in the paper; 0.1 from the readings study, docs/fidelity.md)"),
      // contact law
      real("contact.chi", "%", "1.0", 0.0, 50.0, "adhesion strength: d0 = chi/100 (a_i + a_j) (section 2)"),
      real("contact.eta_n", "kg/s", "8.0e-5", 0.0, inf, "normal viscosity, eq. (1) (Table 1)"),
      real("contact.eta_s", "kg/s", "5.0e-5", 0.0, inf, "tangential viscosity, eq. (2) (Table 1)"),
      real("contact.s", "-", "0.41", 0.0, 10.0, "K_s / K_n, eq. (2)"),
      choice("contact.friction_cap", "\"magnitude\"", {"magnitude", "shifted", "repulsive"},
             "Coulomb cap, eq. (2): mu |f_n|, mu (f_n + k_H d0^1.5), or mu f_in (force of eqs. 1, 3 before adhesion)"),
      choice("contact.branch", "\"unloading\"", {"velocity", "unloading"},
             "departure branch: overlap below its maximum (docs/fidelity.md), or dd/dt < 0"),
      // time step
      {"time.dt", ParamKind::RealOrAuto, "s", "\"auto\"", 0.0, 1.0, {}, "time step, or \"auto\"", true},
      real("time.safety", "-", "0.04", 0.0, 0.2, "auto dt as a fraction of the stiffest contact period (docs/performance.md: the convergence study)", true),
      real("time.overlap_factor", "-", "2.0", 0.0, 100.0, "auto dt: largest overlap expected, in units of d0"),
      real("time.overlap_floor", "%", "1.0", 0.0, 50.0, "auto dt: lower bound of that overlap, % of the diameter",
           true),
      real("time.jump_tolerance", "-", "0.002", 0.0, 1.0,
           "auto dt: an adhesive rebound's speed error from the force jump at departure, k_H d0^1.5 dt / 2 m*, at most "
           "this fraction of the fastest approach (only where such contacts rebound; docs/reliability.md)",
           true),
      flag("time.look_ahead", "true",
           "the force pass also takes the next half kick and drift of the free powders (one pass over them per step "
           "instead of two; the same bits as false)"),
      // neighbour search
      real("neighbor.skin", "-", "0.1", 0.0, 2.0, "neighbour skin in mean diameters", true),
      integer("neighbor.sort_every", "-", "1", 0, 1e9, "spatial sort every N list rebuilds (0: never)"),
      // output
      integer("output.trajectory_every", "steps", "0", 0, 1e12, "trajectory.csv every N steps (0: off)"),
      integer("output.progress_every", "steps", "0", 0, 1e12, "plain progress line every N steps (0: automatic)"),
      integer("output.timeseries_every", "steps", "1000", 1, 1e12, "timeseries.csv row every N steps"),
      integer("output.snapshot_every", "steps", "0", 0, 1e12, "VTU + LAMMPS dump snapshot every N steps (0: stage ends only)"),
      real("output.snapshot_interval", "s", "0.0", 0.0, inf,
           "also a snapshot every this much simulated time (0: off); 1e-4 gives a smooth `crumble movie`"),
      choice("output.vtu_format", "\"binary\"", {"binary", "ascii"}, "VTU point data: raw appended binary, or text"),
      integer("output.checkpoint_every", "steps", "200000", 0, 1e12, "checkpoint every N steps (0: stage ends only)"),
      integer("output.check_every", "steps", "100", 1, 1e9, "blow-up check (finite values, overlaps) every N steps"),
      real("output.max_overlap", "-", "0.2", 0.0, 1.0, "blow-up: overlap above this fraction of a_i + a_j", true),
      // analysis (section 4)
      integer("analysis.lost_contacts", "-", "1", 1, 100, "crack powder: lost at least this many initial contacts"),
      integer("analysis.min_cluster", "-", "7", 1, 1e6, "crack clusters smaller than this are removed"),
      choice("analysis.crack_reference", "\"fracture\"", {"fracture", "relax"},
             "the initial contacts a crack powder loses: the network at the start of the fracture stage "
             "(MODEL.md), or at the start of the relaxation (the one the compression formed)"),
      real("analysis.prefracture_warn", "-", "0.03", 0.0, 1.0,
           "warn when more than this share of the free powders lost a contact of the formed network before the "
           "fracture (the sample must be whole then; docs/fidelity.md)"),
      choice("analysis.prefracture_reference", "\"adhesion\"", {"adhesion", "compression"},
             "the damage before the fracture counts the contacts lost since adhesion first acted on the formed "
             "packing (the settle's start, or the compression's end), or since the compression's end"),
      integer("analysis.map_width", "px", "1600", 100, 20000, "crack map PNG width"),
      real("analysis.box_min_size", "diameters", "1.0", 0.0, 100.0,
           "smallest box of the D_f count, in mean powder diameters", true),
      real("analysis.box_min_occupancy", "-", "8.0", 0.0, 1e6,
           "D_f fits box sizes with at least this many crack powders per occupied box (0: every size down to "
           "box_min_size, as a box count of the crack map would)"),
      real("analysis.progress_strain", "-", "0.01", 0.0, 100.0, "crack analysis every this much fracture strain, rows of fracture_progress.csv (0: none)"),
      flag("analysis.progress_maps", "false", "... and a crack map at each, crack_maps/strain_S.png"),
      // the packing at the start of fracture (analysis/packing_measures.hpp)
      real("analysis.crystal_psi6", "-", "0.7", 0.0, 1.0,
           "crystalline_fraction: the free powders with |psi_6| above this (1: a perfect hexagonal cell)"),
      real("analysis.large_hole", "-", "0.2", 0.0, 1.0,
           "large_hole_fraction: the free powders whose cell is more than this share free, (A_i - pi a_i^2) / A_i "
           "(a touching hexagonal crystal: 0.093)"),
      real("analysis.g6_range", "diameters", "20.0", 1.0, 1e6,
           "g_6(r) and its decay length up to this distance, in mean diameters (at most half the width and height)"),
      // the motion and rigidity of the fracture (analysis/nonaffine.hpp, analysis/rigidity.hpp)
      real("analysis.d2min_cutoff", "diameters", "2.5", 1.0, 1e3,
           "D2_min (Falk and Langer 1998): a powder's neighbours are those within this many mean diameters at the "
           "window's start"),
      real("analysis.d2min_threshold", "diameters^2", "0.01", 0.0, 1e6,
           "rearranging powders: D2_min per neighbour above this many mean diameters squared"),
      real("analysis.d2min_range", "diameters", "20.0", 1.0, 1e6,
           "D2_min's spatial correlation and its decay length up to this distance (at most half the width and height)"),
      real("analysis.modulus_strain", "-", "0.005", 0.0, 1.0,
           "shear modulus: the slope of shear force per width against strain over this much strain from a stage's "
           "start (timeseries.csv rows after its first)", true),
      integer("analysis.rattler_contacts", "-", "2", 1, 100,
              "rattler: a free powder with fewer contacts than this at the start of fracture (frictional discs are "
              "held by two)"),
      // stages: a free flight of given duration
      real("stage.free.duration", "s", "", 0.0, inf, "duration of the free stage", true),
      // stage 1: compression under P_e (Fig. 2 (1)), by a piston wall or homogeneously
      choice("stage.compress.mode", "\"piston\"", {"piston", "affine", "isotropic"},
             "piston: a flat top wall pushed by P_e; affine: height shrinks, every y remapped, rate driven to P_e; "
             "isotropic: height and periodic width shrink, every x and y remapped, each rate driven to P_e"),
      real("stage.compress.pressure", "N/m", "25.0", 0.0, 1e6, "P_e, wall force per unit width (Table 2)", true),
      real("stage.compress.wall_mass", "-", "1.0", 0.0, 1e6, "piston: wall mass in units of one grid row of mean powders", true),
      real("stage.compress.wall_vmax", "m/s", "1.0", 0.0, 1e3, "piston: speed limit of the wall (sets impact speeds; 1.0 chosen in docs/fidelity/grid_spacing)", true),
      real("stage.compress.affine_speed", "m/s", "0.1", 0.0, 1e3, "affine, isotropic: top (and side) speed limit once powders touch (rate = speed / H x pressure error)", true),
      real("stage.compress.rate_max", "1/s", "100.0", 0.0, 1e6, "affine, isotropic: compression rate while no powders touch", true),
      flag("stage.compress.friction", "true", "friction (material.mu) on during this stage"),
      choice("stage.compress.rest_criterion", "\"motion\"", {"motion", "energy"},
             "at rest: powders and wall stop moving over a check window, or kinetic energy below rest_ke"),
      real("stage.compress.rest_window", "s", "1.0e-3", 0.0, 1e3, "motion: positions averaged over windows this long (sampled every check_every steps)", true),
      real("stage.compress.rest_speed", "m/s", "1.0e-3", 0.0, 1e3, "motion: a powder moves if its window-mean position moved faster than this", true),
      real("stage.compress.rest_movers", "-", "1.0e-3", 0.0, 1.0, "motion: at rest when at most this fraction of the powders moves"),
      real("stage.compress.rest_pressure_tol", "-", "0.05", 0.0, 10.0, "motion: at rest only if the window-mean wall force is within this fraction of P_e", true),
      real("stage.compress.rest_ke", "J", "1.0e-12", 0.0, 1.0, "energy: kinetic energy per powder below this", true),
      real("stage.compress.rest_wall_speed", "m/s", "1.0e-3", 0.0, 1e3, "at rest: wall speed below this", true),
      {"stage.compress.max_time", ParamKind::RealOrAuto, "s", "\"auto\"", 0.0, 1e6, {},
       "safety limit on the stage's time; auto: 2 H0 / (wall_vmax or affine_speed)", true},
      integer("stage.compress.check_every", "steps", "1000", 1, 1e9, "rest criteria checked every N steps (the motion window)"),
      flag("stage.compress.adhesion", "false", "adhesion on during this stage (off by default: docs/fidelity.md)"),
      choice("stage.compress.settle", "\"isotropic\"", {"none", "mode", "isotropic"},
             "after rest without adhesion: adhesion on (contact.chi) and the packing brought to rest again under P_e, "
             "in the compression's own mode, or with the height and the periodic width both free (isotropic); none: adhesion comes "
             "with the next stage; skipped when stage.compress.adhesion = true or contact.chi = 0 (docs/fidelity.md, the sample whole before the fracture)"),
      {"stage.compress.settle_ramp", ParamKind::RealOrAuto, "s", "\"auto\"", 0.0, 1e3, {},
       "settle: chi raised from 0 to contact.chi over this much time (0: at once); auto: the time the remap takes to follow "
       "a shrinking of chi % of the height at its top speed, chi/100 H / (settle_gain affine_speed)"},
      real("stage.compress.settle_gain", "-", "0.5", 0.0, 1.0,
           "settle, affine and isotropic remaps: their rate per pressure error, a fraction of the compression's (the "
           "adhesive contacts at overlap d0 are stiffer; at 1 the loop rings)", true),
      // stage 3: relaxation by oscillating shear under P_0 (Fig. 2 (2))
      real("stage.relax.velocity", "m/s", "0.16", 0.0, 1e3, "V_e, gray speed (Table 2)", true),
      real("stage.relax.pressure", "N/m", "100.0", 0.0, 1e6, "P_0 on gray (Table 2)"),
      real("stage.relax.gamma0", "-", "2.35e-2", 0.0, 10.0, "strain amplitude gamma_0 (Table 2)", true),
      real("stage.relax.cycles", "-", "0.5", 0.0, 1e6, "number of triangle-wave cycles (not in the paper; 0.5: docs/fidelity.md)"),
      flag("stage.relax.adhesion", "true", "adhesion on during this stage"),
      real("stage.relax.ramp_strain", "-", "0.0", 0.0, 1.0, "a change of the gray's velocity by V_e takes this much strain at V_e (0: at once; not in the paper)"),
      flag("stage.relax.hold_height", "false", "diagnostic: the gray layer held at its height (no vertical motion, so P_0 does not act)"),
      real("stage.relax.pressure_ramp", "-", "0.0", 0.0, 1.0, "the top load goes from the compression's P_e to P_0 over this much strain at V_e (0: at once; not in the paper)"),
      // stage 4: fracture by steady shear under P_1 (Fig. 2 (3))
      real("stage.fracture.velocity", "m/s", "0.16", 0.0, 1e3, "V_e, gray speed (Table 2)", true),
      real("stage.fracture.pressure", "N/m", "10.0", 0.0, 1e6, "P_1 on gray (Table 2)"),
      real("stage.fracture.drop_fraction", "-", "0.3", 0.0, 1.0, "fractured: shear force below this fraction of its peak"),
      real("stage.fracture.hold_strain", "-", "0.02", 0.0, 10.0, "... held over this much strain"),
      real("stage.fracture.max_strain", "-", "0.3", 0.0, 100.0, "strain limit: stop here if not fractured before", true),
      choice("stage.fracture.end", "\"drop_or_saturation\"", {"drop", "saturation", "drop_or_saturation", "strain"},
             "stop at the shear-force drop, at crack saturation, at whichever comes first, or only at max_strain (both strains recorded)"),
      real("stage.fracture.saturation_strain", "-", "0.04", 0.0, 10.0, "saturated: crack powders grew by at most saturation_growth over this much strain", true),
      real("stage.fracture.saturation_growth", "-", "0.02", 0.0, 10.0, "... as a fraction of the crack powders now"),
      real("stage.fracture.saturation_every", "-", "0.01", 0.0, 10.0, "crack powders counted every this much strain (saturation_strain a multiple of it)", true),
      integer("stage.fracture.window", "steps", "2000", 1, 1e9, "shear force averaged over windows of N steps"),
      flag("stage.fracture.adhesion", "true", "adhesion on during this stage"),
      real("stage.fracture.ramp_strain", "-", "0.0", 0.0, 1.0, "the gray's velocity reaches V_e from its relaxation value at V_e per this much strain (0: at once; not in the paper)"),
      flag("stage.fracture.hold_height", "false", "diagnostic: the gray layer held at its height (no vertical motion, so P_1 does not act)"),
      real("stage.fracture.pressure_ramp", "-", "0.0", 0.0, 1.0, "the gray's pressure goes from P_0 to P_1 over this much strain at V_e (0: at once; not in the paper)"),
  };
  return t;
}
}  // namespace

const std::vector<ParamSpec>& parameter_table() {
  static const std::vector<ParamSpec> t = make_table();
  return t;
}

const ParamSpec* find_param(std::string_view key) {
  for (const auto& s : parameter_table())
    if (s.key == key) return &s;
  return nullptr;
}

std::vector<std::string> stage_types() {
  std::set<std::string> types;
  for (const auto& s : parameter_table())
    if (s.key.rfind("stage.", 0) == 0) {
      const auto rest = s.key.substr(6);
      types.insert(rest.substr(0, rest.find('.')));
    }
  return {types.begin(), types.end()};
}

namespace {
template <class T>
const T& get_as(const std::map<std::string, ParamValue>& m, const std::string& k, const char* what) {
  const auto it = m.find(k);
  if (it == m.end()) throw ConfigError(fmt::format("parameter '{}' is not set", k));
  if (const T* v = std::get_if<T>(&it->second)) return *v;
  throw ConfigError(fmt::format("parameter '{}' is not {}", k, what));
}
}  // namespace

double StageConfig::real(const std::string& k) const { return get_as<double>(values, k, "a number"); }
std::int64_t StageConfig::integer(const std::string& k) const { return get_as<std::int64_t>(values, k, "an integer"); }
bool StageConfig::flag(const std::string& k) const { return get_as<bool>(values, k, "a boolean"); }
std::string StageConfig::text(const std::string& k) const { return get_as<std::string>(values, k, "a string"); }
bool StageConfig::is_auto(const std::string& k) const {
  const auto it = values.find(k);
  return it != values.end() && std::holds_alternative<std::string>(it->second);
}

double ParamSet::real(const std::string& k) const { return get_as<double>(values, k, "a number"); }
std::int64_t ParamSet::integer(const std::string& k) const { return get_as<std::int64_t>(values, k, "an integer"); }
bool ParamSet::flag(const std::string& k) const { return get_as<bool>(values, k, "a boolean"); }
std::string ParamSet::text(const std::string& k) const { return get_as<std::string>(values, k, "a string"); }
std::array<double, 2> ParamSet::range(const std::string& k) const {
  return get_as<std::array<double, 2>>(values, k, "a [lo, hi] pair");
}
bool ParamSet::is_auto(const std::string& k) const {
  const auto it = values.find(k);
  return it != values.end() && std::holds_alternative<std::string>(it->second);
}

std::string to_toml_literal(const ParamValue& v) {
  struct V {
    std::string operator()(double d) const {
      const std::string s = fmt::format("{}", d);  // shortest text that reads back to d
      return s.find_first_of(".eEn") == std::string::npos ? s + ".0" : s;
    }
    std::string operator()(std::int64_t i) const { return fmt::format("{}", i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const {
      std::string o = "\"";
      for (char c : s) {
        if (c == '"' || c == '\\') o += '\\';
        o += c;
      }
      return o + "\"";
    }
    std::string operator()(const std::array<double, 2>& a) const {
      return fmt::format("[{}, {}]", (*this)(a[0]), (*this)(a[1]));
    }
  };
  return std::visit(V{}, v);
}

static std::string bounds_text(const ParamSpec& s) {
  return fmt::format("{}{}, {}]", s.lo_open ? "(" : "[", s.lo, s.hi);
}

ParamValue check_value(const ParamSpec& s, const ParamValue& v, const std::string& where) {
  auto in_range = [&](double x) {
    if (!std::isfinite(x) || x < s.lo || x > s.hi || (s.lo_open && x == s.lo))
      throw ConfigError(fmt::format("{}: '{}' = {} is out of range {}{}", where, s.key, x, bounds_text(s),
                                    s.unit.empty() || s.unit == "-" ? "" : " " + s.unit));  // "-": no unit
    return x;
  };
  switch (s.kind) {
    case ParamKind::Real:
    case ParamKind::RealOrAuto:
      if (const auto* d = std::get_if<double>(&v)) return in_range(*d);
      if (const auto* i = std::get_if<std::int64_t>(&v)) return in_range(static_cast<double>(*i));
      if (s.kind == ParamKind::RealOrAuto)
        if (const auto* t = std::get_if<std::string>(&v); t && *t == "auto") return std::string("auto");
      throw ConfigError(fmt::format("{}: '{}' must be a number{} ({})", where, s.key,
                                    s.kind == ParamKind::RealOrAuto ? " or \"auto\"" : "", s.help));
    case ParamKind::Integer:
      if (const auto* i = std::get_if<std::int64_t>(&v)) {
        in_range(static_cast<double>(*i));
        return *i;
      }
      throw ConfigError(fmt::format("{}: '{}' must be an integer ({})", where, s.key, s.help));
    case ParamKind::Bool:
      if (std::holds_alternative<bool>(v)) return v;
      throw ConfigError(fmt::format("{}: '{}' must be true or false ({})", where, s.key, s.help));
    case ParamKind::Text:
      if (std::holds_alternative<std::string>(v)) return v;
      throw ConfigError(fmt::format("{}: '{}' must be a string ({})", where, s.key, s.help));
    case ParamKind::Choice:
      if (const auto* t = std::get_if<std::string>(&v)) {
        if (std::find(s.choices.begin(), s.choices.end(), *t) != s.choices.end()) return v;
        throw ConfigError(fmt::format("{}: '{}' = \"{}\" is not one of: {}", where, s.key, *t,
                                      fmt::join(s.choices, ", ")));
      }
      throw ConfigError(fmt::format("{}: '{}' must be one of: {}", where, s.key, fmt::join(s.choices, ", ")));
    case ParamKind::Range:
      if (const auto* a = std::get_if<std::array<double, 2>>(&v)) {
        if (!((*a)[0] < (*a)[1]) && !((*a)[0] == 0.0 && (*a)[1] == 0.0))
          throw ConfigError(fmt::format("{}: '{}' = [{}, {}] needs lo < hi", where, s.key, (*a)[0], (*a)[1]));
        return v;
      }
      throw ConfigError(fmt::format("{}: '{}' must be a pair [lo, hi] of numbers ({})", where, s.key, s.help));
  }
  return v;
}

std::vector<std::string> nearest_keys(std::string_view key, const std::vector<std::string>& known) {
  auto dist = [](std::string_view a, std::string_view b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::vector<std::pair<std::size_t, std::string>> d;
  for (const auto& k : known) d.emplace_back(dist(key, k), k);
  std::sort(d.begin(), d.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < d.size() && i < 3; ++i) out.push_back(d[i].second);
  return out;
}

}  // namespace crumble
