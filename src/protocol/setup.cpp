#include "protocol/setup.hpp"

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

std::string choose_time_step(Engine& e, const ParamSet& ps) {
  const double mean_a = std::accumulate(e.p.radius.begin(), e.p.radius.end(), 0.0) / static_cast<double>(e.p.size());
  e.set.skin = ps.real("neighbor.skin") * 2.0 * mean_a;
  e.set.sort_every = static_cast<int>(ps.integer("neighbor.sort_every"));
  const auto c = auto_time_step(e.p, e.cp, ps.real("material.rho"), ps.real("time.overlap_factor"),
                                ps.real("time.overlap_floor"), ps.real("time.safety"));
  if (ps.is_auto("time.dt")) {
    e.set.dt = c.dt;
    return "auto " + c.reason;
  }
  e.set.dt = ps.real("time.dt");
  return fmt::format("dt = {:.4g} s given ({:.3g} of the stiffest contact period {:.4g} s; auto would be {:.4g} s)",
                     e.set.dt, e.set.dt / c.period, c.period, c.dt);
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
