// The engine's exact state in checkpoints (Engine::save, Engine::load) and the checks
// that refuse a state the engine could not have written.
#include "integrate/engine.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/binary_stream.hpp"

namespace crumble {

namespace {
// Structs holding bools or enums go field by field, so that a loaded flag or enum is
// always a valid value (BinaryReader refuses others).
void put_box(BinaryWriter& w, const Box& b) {
  for (double v : {b.xlo, b.xhi, b.ylo, b.yhi}) w.put(v);
  w.put(b.periodic_y);
}

Box get_box(BinaryReader& r) {
  Box b;
  b.xlo = r.get<double>();
  b.xhi = r.get<double>();
  b.ylo = r.get<double>();
  b.yhi = r.get<double>();
  b.periodic_y = r.get_bool();
  return b;
}

void put_contact(BinaryWriter& w, const ContactParams& c) {
  for (double v : {c.hertz.E, c.hertz.nu, c.chi, c.eta_n, c.eta_s, c.s, c.mu}) w.put(v);
  w.put(c.cap_mode);
  w.put(c.branch);
}

ContactParams get_contact(BinaryReader& r) {
  ContactParams c;
  for (double* v : {&c.hertz.E, &c.hertz.nu, &c.chi, &c.eta_n, &c.eta_s, &c.s, &c.mu}) *v = r.get<double>();
  c.cap_mode = r.get_enum(FrictionCap::Repulsive);
  c.branch = r.get_enum(BranchRule::Unloading);
  return c;
}

void put_settings(BinaryWriter& w, const EngineSettings& s) {
  w.put(s.dt);
  w.put(s.skin);
  w.put<std::int32_t>(s.sort_every);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(s.kernel));
}

EngineSettings get_settings(BinaryReader& r) {
  EngineSettings s;
  s.dt = r.get<double>();
  s.skin = r.get<double>();
  s.sort_every = r.get<std::int32_t>();
  const auto k = r.get<std::uint8_t>();
  if (k > static_cast<std::uint8_t>(KernelKind::Reference)) throw std::runtime_error("inconsistent content: kernel kind");
  s.kernel = static_cast<KernelKind>(k);
  return s;
}

void put_walls(BinaryWriter& w, const std::vector<FlatWall>& ws) {
  w.put<std::uint64_t>(ws.size());
  for (const auto& f : ws) {
    w.put(f.y);
    w.put(f.vy);
    w.put(f.top);
    w.put(f.movable);
    for (double v : {f.mass, f.pressure, f.vmax, f.contact_force}) w.put(v);
    w.put(f.contacts);
  }
}

std::vector<FlatWall> get_walls(BinaryReader& r) {
  const auto n = r.get<std::uint64_t>();
  if (n > 16) throw std::runtime_error(fmt::format("inconsistent content: {} walls", n));
  std::vector<FlatWall> ws(n);
  for (auto& f : ws) {
    f.y = r.get<double>();
    f.vy = r.get<double>();
    f.top = r.get_bool();
    f.movable = r.get_bool();
    for (double* v : {&f.mass, &f.pressure, &f.vmax, &f.contact_force}) *v = r.get<double>();
    f.contacts = r.get<std::uint32_t>();
  }
  return ws;
}

void put_rigid(BinaryWriter& w, const RigidLayer& g) {
  for (double v : {g.vx, g.vy, g.pressure, g.mass, g.x_disp, g.y_disp, g.fx, g.fy}) w.put(v);
  w.put(g.free_y);
}

RigidLayer get_rigid(BinaryReader& r) {
  RigidLayer g;
  for (double* v : {&g.vx, &g.vy, &g.pressure, &g.mass, &g.x_disp, &g.y_disp, &g.fx, &g.fy}) *v = r.get<double>();
  g.free_y = r.get_bool();
  return g;
}

[[noreturn]] void inconsistent(const std::string& what) { throw std::runtime_error("inconsistent content: " + what); }

// CSR index of n rows over m entries: start[0] = 0, non-decreasing, start[n] = m.
void check_csr(const std::vector<std::uint32_t>& start, std::size_t n, std::size_t m, const char* name) {
  if (start.size() != n + 1 || start[0] != 0 || start[n] != m) inconsistent(fmt::format("pair index {}", name));
  for (std::size_t a = 0; a < n; ++a)
    if (start[a] > start[a + 1]) inconsistent(fmt::format("pair index {} decreases", name));
}

}  // namespace

void Engine::save(BinaryWriter& w) const {
  for (const auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.torque, &p.radius, &p.inv_mass,
                        &p.inv_inertia, &p.mass})
    w.put_vec(*v);
  w.put_vec(p.group);
  w.put_vec(p.id);
  put_box(w, box);
  put_contact(w, cp);
  put_settings(w, set);
  put_walls(w, walls);
  put_rigid(w, rigid);
  w.put(has_rigid);
  w.put(time);
  w.put(step_count);
  w.put(rebuilds);
  w.put<std::uint64_t>(touching);
  w.put_vec(x0_);
  w.put_vec(y0_);
  w.put(max_radius_);
  w.put_vec(cl_.i);
  w.put_vec(cl_.j);
  w.put_vec(cl_.imx);
  w.put_vec(cl_.imy);
  w.put_vec(cl_.kh);
  w.put_vec(cl_.pull);
  w.put_vec(cl_.ds);
  w.put_vec(cl_.dmax);
  w.put_vec(cl_.fx);
  w.put_vec(cl_.fy);
  w.put_vec(cl_.fs);
  w.put_vec(cl_.touching);
  w.put_vec(cl_.istart);
  w.put_vec(cl_.jstart);
  w.put_vec(cl_.jpairs);
}

void Engine::load(BinaryReader& r) {
  for (auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.torque, &p.radius, &p.inv_mass,
                  &p.inv_inertia, &p.mass})
    r.get_vec(*v);
  r.get_vec(p.group);
  for (auto g : p.group)
    if (g > static_cast<std::uint8_t>(Group::Rigid)) inconsistent("powder group");
  r.get_vec(p.id);
  box = get_box(r);
  cp = get_contact(r);
  set = get_settings(r);
  walls = get_walls(r);
  rigid = get_rigid(r);
  has_rigid = r.get_bool();
  time = r.get<double>();
  step_count = r.get<std::int64_t>();
  rebuilds = r.get<std::int64_t>();
  touching = r.get<std::uint64_t>();
  r.get_vec(x0_);
  r.get_vec(y0_);
  max_radius_ = r.get<double>();
  r.get_vec(cl_.i);
  r.get_vec(cl_.j);
  r.get_vec(cl_.imx);
  r.get_vec(cl_.imy);
  r.get_vec(cl_.kh);
  r.get_vec(cl_.pull);
  r.get_vec(cl_.ds);
  r.get_vec(cl_.dmax);
  r.get_vec(cl_.fx);
  r.get_vec(cl_.fy);
  r.get_vec(cl_.fs);
  r.get_vec(cl_.touching);
  r.get_vec(cl_.istart);
  r.get_vec(cl_.jstart);
  r.get_vec(cl_.jpairs);
  ahead_ = false;
  check_loaded();
}

void Engine::check_loaded() const {
  // What the step relies on: equal lengths, ids 0..n-1 once each, pair indices in range
  // and the CSR indices of the pair list consistent with it.
  const std::size_t n = p.x.size();
  if (n == 0) inconsistent("no powders");
  if (n > std::numeric_limits<std::uint32_t>::max()) inconsistent("too many powders");
  for (const auto* v : {&p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.torque, &p.radius, &p.inv_mass, &p.inv_inertia,
                        &p.mass, &x0_, &y0_})
    if (v->size() != n) inconsistent("powder arrays of different lengths");
  if (p.group.size() != n || p.id.size() != n) inconsistent("powder arrays of different lengths");
  std::vector<char> seen(n, 0);
  for (auto id : p.id) {
    if (id < 0 || static_cast<std::size_t>(id) >= n || seen[static_cast<std::size_t>(id)]) inconsistent("powder ids");
    seen[static_cast<std::size_t>(id)] = 1;
  }
  if (!(box.xlo < box.xhi) || !(box.ylo < box.yhi) || !std::isfinite(box.lx()) || !std::isfinite(box.ly()))
    inconsistent("box extent");
  if (!(set.dt > 0.0) || !std::isfinite(set.dt) || !(set.skin > 0.0) || !std::isfinite(set.skin))
    inconsistent("time step or skin");
  const std::size_t m = cl_.i.size();
  for (const auto* v : {&cl_.kh, &cl_.pull, &cl_.ds, &cl_.dmax, &cl_.fx, &cl_.fy, &cl_.fs})
    if (v->size() != m) inconsistent("pair arrays of different lengths");
  if (cl_.j.size() != m || cl_.imx.size() != m || cl_.imy.size() != m || cl_.touching.size() != m ||
      cl_.jpairs.size() != m)
    inconsistent("pair arrays of different lengths");
  if (touching > m) inconsistent("touching count");
  check_csr(cl_.istart, n, m, "by i");
  check_csr(cl_.jstart, n, m, "by j");
  for (std::size_t a = 0; a < n; ++a) {
    for (std::uint32_t k = cl_.istart[a]; k < cl_.istart[a + 1]; ++k)
      if (cl_.i[k] != a || cl_.j[k] >= n) inconsistent("pair list");
    for (std::uint32_t t = cl_.jstart[a]; t < cl_.jstart[a + 1]; ++t)
      if (cl_.jpairs[t] >= m || cl_.j[cl_.jpairs[t]] != a) inconsistent("pair list by j");
  }
  for (std::size_t k = 0; k < m; ++k)
    if (cl_.imx[k] < -1 || cl_.imx[k] > 1 || cl_.imy[k] < -1 || cl_.imy[k] > 1) inconsistent("pair image");
}

}  // namespace crumble
