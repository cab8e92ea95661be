#include "protocol/setup.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include <fmt/format.h>

#include "integrate/time_step.hpp"
#include "io/particle_csv.hpp"

namespace crumble {

ContactParams contact_params(const ParamSet& ps) {
  ContactParams c;
  c.hertz.E = ps.real("material.E");
  c.hertz.nu = ps.real("material.nu");
  c.mu = ps.real("material.mu");
  c.chi = ps.real("contact.chi");
  c.eta_n = ps.real("contact.eta_n");
  c.eta_s = ps.real("contact.eta_s");
  c.s = ps.real("contact.s");
  const std::string cap = ps.text("contact.friction_cap");
  c.cap_mode = cap == "shifted" ? FrictionCap::Shifted : cap == "repulsive" ? FrictionCap::Repulsive : FrictionCap::Magnitude;
  c.branch = ps.text("contact.branch") == "unloading" ? BranchRule::Unloading : BranchRule::Velocity;
  return c;
}

SampleSpec sample_spec(const ParamSet& ps) {
  SampleSpec s;
  s.nx = static_cast<int>(ps.integer("sample.nx"));
  s.ny = static_cast<int>(ps.integer("sample.ny"));
  s.a0 = ps.real("sample.a0");
  s.delta = ps.real("sample.delta");
  s.truncation = ps.real("sample.truncation");
  s.seed = static_cast<std::uint64_t>(ps.integer("sample.seed"));
  s.spacing = ps.real("sample.spacing");
  s.jitter = ps.real("sample.jitter");
  s.random = ps.text("sample.lattice") == "random";
  s.hex = ps.text("sample.lattice") == "hex" || s.random;
  s.rho = ps.real("material.rho");
  return s;
}

std::string particle_file_path(const ParamSet& ps) {
  std::filesystem::path path(ps.text("particles.file"));
  if (path.is_relative()) path = std::filesystem::path(ps.base_dir) / path;
  return path.string();
}

std::vector<ApproachSpeed> approach_speeds(const Particles& p, bool walls, const ParamSet& ps) {
  std::vector<ApproachSpeed> out;
  auto adhesive = [&](const StageConfig& st) {
    return ps.real("contact.chi") > 0 && (!st.values.count("adhesion") || st.flag("adhesion"));
  };
  bool any_adhesive = false;
  for (const auto& st : ps.stages) any_adhesive = any_adhesive || adhesive(st);
  if (p.size() > 0) {
    // The bounding box of the velocities: its diagonal bounds every |v_i - v_j|.
    const auto [vx0, vx1] = std::minmax_element(p.vx.begin(), p.vx.end());
    const auto [vy0, vy1] = std::minmax_element(p.vy.begin(), p.vy.end());
    const double rel = std::hypot(*vx1 - *vx0, *vy1 - *vy0);
    if (rel > 0) out.push_back({rel, any_adhesive, "the powders' initial relative speeds"});
    double vmax = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) vmax = std::max(vmax, std::hypot(p.vx[i], p.vy[i]));
    if (walls && vmax > 0) out.push_back({vmax, false, "a powder's initial speed against a wall (no adhesion)"});
  }
  // A powder struck by a boundary much heavier than itself leaves at up to twice the
  // boundary's speed.
  for (const auto& st : ps.stages) {
    double v = 0.0;
    std::string key;
    if (st.type == "compress")
      key = st.text("mode") == "piston" ? "wall_vmax" : "affine_speed";
    else if (st.type == "relax" || st.type == "fracture")
      key = "velocity";
    if (key.empty()) continue;
    v = 2.0 * st.real(key);
    if (v > 0) out.push_back({v, adhesive(st), fmt::format("2 x stage.{}.{}", st.type, key)});
  }
  return out;
}

TimeStepRule time_step_rule(const Particles& p, bool walls, const ParamSet& ps) {
  TimeStepRule r;
  r.overlap_factor = ps.real("time.overlap_factor");
  r.overlap_floor_percent = ps.real("time.overlap_floor");
  r.safety = ps.real("time.safety");
  r.jump_tolerance = ps.real("time.jump_tolerance");
  r.speeds = approach_speeds(p, walls, ps);
  return r;
}

std::string choose_time_step(Engine& e, const ParamSet& ps) {
  const double mean_a = std::accumulate(e.p.radius.begin(), e.p.radius.end(), 0.0) / static_cast<double>(e.p.size());
  e.set.skin = ps.real("neighbor.skin") * 2.0 * mean_a;
  e.set.sort_every = static_cast<int>(ps.integer("neighbor.sort_every"));
  const double rho = ps.real("material.rho");
  const TimeStepRule rule = time_step_rule(e.p, !e.walls.empty(), ps);
  const auto c = auto_time_step(e.p, e.cp, rho, rule);
  if (ps.is_auto("time.dt")) {
    e.set.dt = c.dt;
    return "auto " + c.reason;
  }
  e.set.dt = ps.real("time.dt");
  std::string out = fmt::format(
      "dt = {:.4g} s given ({:.3g} of the stiffest contact period {:.4g} s; auto would be "
      "{:.4g} s, set by {})",
      e.set.dt, e.set.dt / c.period, c.period, c.dt, c.bound);
  if (e.set.dt <= c.dt) return out;
  // Coarser than the rule: name the slowest approach it cannot resolve.
  auto speeds = rule.speeds;
  std::sort(speeds.begin(), speeds.end(), [](const auto& a, const auto& b) { return a.v < b.v; });
  speeds.insert(speeds.begin(), ApproachSpeed{0.0, false, "contacts at rest"});
  for (const auto& s : speeds)
    if (const double need = required_time_step(e.p, e.cp, rho, rule, s); e.set.dt > need)
      return out + fmt::format(
                       "\nwarning: {}time.dt = {:.4g} s is coarser than the {:.4g} s that {} need{}: such "
                       "contacts are not resolved (rebound speeds and contact times off by more than the auto "
                       "step allows); use time.dt = \"auto\" or at most {:.4g} s",
                       ps.where("time.dt"), e.set.dt, need,
                       s.v > 0 ? fmt::format("contacts at {:.4g} m/s ({})", s.v, s.source) : s.source,
                       s.v > 0 ? "" : " (the expected overlap)", c.dt);
  return out;
}

std::string setup_file_case(Engine& e, const ParamSet& ps) {
  const std::string file = ps.text("particles.file");
  if (file.empty()) throw ConfigError("particles.file: a case without [sample] needs a particle file");
  const std::filesystem::path path(particle_file_path(ps));
  e.p = read_particle_csv(path.string(), ps.real("material.rho"));
  e.cp = contact_params(ps);
  const auto bx = ps.range("box.x"), by = ps.range("box.y");
  if (!(bx[0] < bx[1])) throw ConfigError("box.x: needs [lo, hi] with lo < hi for a particle-file case");
  if (!(by[0] < by[1])) throw ConfigError("box.y: needs [lo, hi] with lo < hi for a particle-file case");
  e.box = Box{bx[0], bx[1], by[0], by[1], !ps.flag("box.y_walls")};
  e.walls.clear();
  if (ps.flag("box.y_walls")) e.walls = closing_walls(by[0], by[1]);
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    if (e.p.y[i] < by[0] || e.p.y[i] > by[1])
      throw ConfigError(fmt::format("{}: particle {} at y = {} lies outside box.y [{}, {}]", path.string(), i, e.p.y[i],
                                    by[0], by[1]));
  }
  return choose_time_step(e, ps);
}

}  // namespace crumble
