#include "integrate/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "contact/kick.hpp"
#include "contact/pair_kernel.hpp"
#include "core/reduce.hpp"
#include "io/binary_stream.hpp"

namespace crumble {

void Engine::init() {
  ahead_ = false;
  if (p.size() == 0) throw std::runtime_error("engine: no particles");
  max_radius_ = *std::max_element(p.radius.begin(), p.radius.end());
  const double cutoff = 2.0 * max_radius_ + set.skin;
  if (box.lx() < 2.0 * cutoff)
    throw std::runtime_error(fmt::format("box width {:.4g} m is below twice the interaction range {:.4g} m", box.lx(),
                                         cutoff));
  if (box.periodic_y && box.ly() < 2.0 * cutoff)
    throw std::runtime_error(fmt::format("periodic box height {:.4g} m is below twice the interaction range {:.4g} m",
                                         box.ly(), cutoff));
  sum_rigid_mass();
  rebuild();
  compute_forces(false, false);
}

void Engine::wrap_positions() {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = box.wrap_x(p.x[i]);
    p.y[i] = box.wrap_y(p.y[i]);
  }
}

void Engine::rebuild() {
  ahead_ = false;  // a rebuild by hand; step() takes the packed state before its own
  wrap_positions();
  const double cell = 2.0 * max_radius_ + set.skin;
  if (set.sort_every > 0 && rebuilds % set.sort_every == 0 && set.kernel == KernelKind::Fast) {
    // Spatial sort: order powders by cell for locality; the history follows the order.
    cells_.build(p, box, cell);
    p.permute(cells_.items);
    cl_.save_history(cells_.items);
    cells_.follow_sort();
  } else {
    cells_.build(p, box, cell);
  }
  if (set.kernel == KernelKind::Fast) cl_.build(p, box, cells_, set.skin, cp);
  x0_ = p.x;
  y0_ = p.y;
  if (set.kernel == KernelKind::Fast) pack_particles(p, cl_);  // positions wrapped, powders re-sorted
  ++rebuilds;
}

void Engine::wall_forces(std::vector<WallHit>* hits) {
  if (hits != nullptr) hits->clear();
  if (walls.empty()) return;
  const std::size_t n = p.size();
  // Between list rebuilds a powder moves at most skin/2 from its rebuild position, so
  // only powders whose gap to the wall was below the skin there can touch it while the
  // wall itself has moved less than skin/2 since they were picked. (The reference
  // kernel keeps no rebuild positions: every free powder is a candidate, every step.)
  const bool fast = set.kernel == KernelKind::Fast && y0_.size() == n;
  const bool fresh_list = wall_reach_rebuild_ != rebuilds || wall_reach_.size() != walls.size();
  const bool packed = set.kernel == KernelKind::Fast && cl_.packed.size() == n;
  const PackedParticle* P = cl_.packed.data();
  wall_reach_.resize(walls.size());
  for (std::size_t k = 0; k < walls.size(); ++k) {
    auto& w = walls[k];
    auto& r = wall_reach_[k];
    if (!fast || fresh_list || r.top != w.top || std::abs(w.y - r.y) > 0.5 * set.skin) {
      r.near.clear();
      r.y = w.y;
      r.top = w.top;
      for (std::size_t i = 0; i < n; ++i) {
        if (p.group_of(i) != Group::Free) continue;
        const double y = fast ? y0_[i] : p.y[i];
        const double gap = w.top ? w.y - (y + p.radius[i]) : (y - p.radius[i]) - w.y;
        if (!fast || gap < set.skin) r.near.push_back(static_cast<std::uint32_t>(i));
      }
    }
    const double sign = w.top ? 1.0 : -1.0;  // wall normal into the wall
    double force = 0.0;
    std::uint32_t contacts = 0;
    for (const std::uint32_t i : r.near) {  // index order: the same sum on any thread count
      // The half-step state: the packed line's (fast kernel: after a look-ahead, p holds
      // the last step's state), or p's.
      const double y = packed ? P[i].y : p.y[i], vy = packed ? P[i].vy : p.vy[i];
      const double d = w.top ? y + p.radius[i] - w.y : w.y - (y - p.radius[i]);
      if (d <= 0.0) continue;
      const double kH = Hertz::k_H_wall(cp.hertz, p.radius[i]);
      const double ddot = sign * (vy - w.vy);
      const double f = NormalDamping::f_in(Hertz::elastic(kH, d, std::sqrt(d)), cp.eta_n, ddot);
      if (hits != nullptr) hits->push_back({i, -sign * f});
      else p.fy[i] -= sign * f;
      force += f;
      ++contacts;
    }
    w.contact_force = force;
    w.contacts = contacts;
  }
  wall_reach_rebuild_ = rebuilds;
}

void Engine::compute_forces(bool advance, bool packed_fresh) {
  ahead_ = false;
  const double dt = advance ? set.dt : 0.0;  // dt = 0: history not advanced
  if (set.kernel == KernelKind::Fast) {
    touching = pair_forces_gather(p, box, cl_, cp, dt, true, nullptr, packed_fresh);
  } else {
    touching = ref_.compute(p, box, cp, dt);
  }
  wall_forces(nullptr);
  rigid_sums();
}

const std::vector<std::uint32_t>& Engine::rigid_powders() {
  // Every change of order or groups goes through rebuild(), which counts.
  if (rigid_list_rebuild_ != rebuilds || rigid_list_size_ != p.size()) {
    rigid_list_.clear();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.group_of(i) == Group::Rigid) rigid_list_.push_back(static_cast<std::uint32_t>(i));
    rigid_list_rebuild_ = rebuilds;
    rigid_list_size_ = p.size();
  }
  return rigid_list_;
}

const std::vector<std::pair<std::uint32_t, std::uint32_t>>& Engine::bound_runs() {
  if (bound_runs_rebuild_ != rebuilds || bound_runs_size_ != p.size()) {
    bound_runs_.clear();
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (p.group_of(i) == Group::Free) continue;
      if (!bound_runs_.empty() && bound_runs_.back().second == i) ++bound_runs_.back().second;
      else bound_runs_.emplace_back(i, i + 1);
    }
    bound_runs_rebuild_ = rebuilds;
    bound_runs_size_ = p.size();
  }
  return bound_runs_;
}

void Engine::rigid_sums() {
  if (!has_rigid) return;
  double fx = 0.0, fy = 0.0;
  for (const std::uint32_t i : rigid_powders()) {  // index order: the same sum on any thread count
    fx += p.fx[i];
    fy += p.fy[i];
  }
  rigid.fx = fx;
  rigid.fy = fy;
}

void Engine::set_contact(const ContactParams& c) {
  // dmax is tracked under the unloading rule only: switching to it starts each touching
  // contact from its present overlap (or the larger value it still holds).
  const bool start_dmax = cp.branch != BranchRule::Unloading && c.branch == BranchRule::Unloading;
  cp = c;
  ahead_ = false;
  if (start_dmax && set.kernel == KernelKind::Fast) {
    for (std::size_t k = 0; k < cl_.size(); ++k) {
      const std::size_t a = cl_.i[k], b = cl_.j[k];
      const double dx = p.x[b] + cl_.imx[k] * box.lx() - p.x[a], dy = p.y[b] + cl_.imy[k] * box.ly() - p.y[a];
      const double d = p.radius[a] + p.radius[b] - std::sqrt(dx * dx + dy * dy);
      if (d > 0.0) cl_.dmax[k] = std::max(cl_.dmax[k], d);
    }
  }
  const double kh_material = Hertz::material(cp.hertz);
  for (std::size_t k = 0; k < cl_.size(); ++k) {
    const double ai = p.radius[cl_.i[k]], aj = p.radius[cl_.j[k]];
    cl_.kh[k] = Hertz::k_H(kh_material, ai, aj);
    cl_.pull[k] = cp.chi > 0.0 ? PaperAdhesion::pull(cl_.kh[k], PaperAdhesion::d0(cp.chi, ai, aj)) : 0.0;
  }
}

void Engine::mirror_y(double lo, double hi) {
  ahead_ = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.y[i] = lo + hi - p.y[i];
    p.vy[i] = -p.vy[i];
    p.omega[i] = -p.omega[i];
    p.fy[i] = -p.fy[i];  // the last force pass's, which the next half kick uses
    p.torque[i] = -p.torque[i];
  }
  for (auto& ds : cl_.ds) ds = -ds;
  for (auto& [key, h] : ref_.history) h.ds = -h.ds;
}

void Engine::sum_rigid_mass() {
  rigid.mass = 0.0;
  has_rigid = false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.group_of(i) == Group::Rigid) {
      rigid.mass += p.mass[i];
      has_rigid = true;
    }
}

void Engine::refresh_groups() {
  sum_rigid_mass();
  rebuild();
  // Pairs inside a group were dropped and the list's touching flags start anew: one
  // pass without advancing the history makes flags, count, forces and the gray sums
  // those of the new groups (a checkpoint or touching_pairs() right after reads them).
  compute_forces(false, false);
}

std::vector<std::pair<std::int64_t, std::int64_t>> Engine::touching_pairs() const {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  for (std::size_t k = 0; k < cl_.size(); ++k)
    if (cl_.touching[k]) out.push_back(std::minmax(p.id[cl_.i[k]], p.id[cl_.j[k]]));
  std::sort(out.begin(), out.end());
  return out;
}

std::array<double, 3> Engine::contact_virial() const {
  if (set.kernel != KernelKind::Fast) return ref_.virial;
  // Pairs not touching carry zero force.
  return deterministic_sum<3>(cl_.size(), [&](std::size_t k, std::array<double, 3>& acc) {
    const std::size_t a = cl_.i[k], b = cl_.j[k];
    const double dx = p.x[b] + cl_.imx[k] * box.lx() - p.x[a], dy = p.y[b] + cl_.imy[k] * box.ly() - p.y[a];
    acc[0] -= dx * cl_.fx[k];  // cl_.fx: force on i
    acc[1] -= dy * cl_.fy[k];
    acc[2] -= dx * cl_.fy[k];
  });
}

std::vector<std::uint32_t> Engine::contact_counts() const {
  std::vector<std::uint32_t> c(p.size(), 0);
  for (std::size_t k = 0; k < cl_.size(); ++k)
    if (cl_.touching[k]) {
      ++c[cl_.i[k]];
      ++c[cl_.j[k]];
    }
  return c;
}

Engine::Fault Engine::check(double max_fraction) const {
  Fault f;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.vx[i]) || !std::isfinite(p.vy[i]) ||
        !std::isfinite(p.omega[i])) {
      f = {true, p.id[i], fmt::format("non-finite position or velocity of powder {}", p.id[i])};
      return f;
    }
  }
  for (std::size_t k = 0; k < cl_.size(); ++k) {
    const std::size_t a = cl_.i[k], b = cl_.j[k];
    const double dx = p.x[b] + cl_.imx[k] * box.lx() - p.x[a], dy = p.y[b] + cl_.imy[k] * box.ly() - p.y[a];
    const double sa = p.radius[a] + p.radius[b];
    const double d = sa - std::sqrt(dx * dx + dy * dy);
    if (d > max_fraction * sa) {
      f = {true, p.id[a],
           fmt::format("overlap of powders {} and {} is {:.3g} of a_i + a_j (limit {})", p.id[a], p.id[b], d / sa,
                       max_fraction)};
      return f;
    }
  }
  for (const auto& w : walls)
    if (!std::isfinite(w.y) || !std::isfinite(w.vy)) return {true, -1, "non-finite wall position"};
  if (has_rigid && !std::isfinite(rigid.vy)) return {true, -1, "non-finite gray-layer velocity"};
  return f;
}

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

namespace {
template <bool Drift>
int kick_all(const KickDrift& q, std::size_t n) {
  if (n <= parallel_min) return kick_range<Drift>(q, 0, n);
  constexpr std::size_t chunk = 1024;
  const std::size_t nb = (n + chunk - 1) / chunk;
  int over = 0;
#pragma omp parallel for schedule(static) reduction(| : over)
  for (std::size_t b = 0; b < nb; ++b) over |= kick_range<Drift>(q, b * chunk, std::min(n, (b + 1) * chunk));
  return over;
}
}  // namespace

void Engine::kick(double h) {
  const std::size_t n = p.size();
  const double vx_r = rigid.vx;
  if (has_rigid && rigid.free_y) rigid.vy += h * (rigid.fy - rigid.pressure * box.lx()) / rigid.mass;
  const double vy_r = has_rigid && rigid.free_y ? rigid.vy : 0.0;
  const KickDrift q{h,       0.0,     vx_r,    vy_r,    0.0,     p.group.data(), p.fx.data(), p.fy.data(),
                    p.torque.data(), p.inv_mass.data(), p.inv_inertia.data(), nullptr, nullptr, nullptr,
                    p.vx.data(), p.vy.data(), p.omega.data(), nullptr, nullptr, nullptr, fixed_vx};
  kick_all<false>(q, n);
  kick_walls(h);
}

void Engine::drift() {
  const std::size_t n = p.size();
  const double dt = set.dt;
#pragma omp parallel for simd schedule(static) if (n > parallel_min)
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
  }
  if (has_rigid) {
    rigid.x_disp += dt * rigid.vx;
    if (rigid.free_y) rigid.y_disp += dt * rigid.vy;
  }
  for (auto& w : walls)
    if (w.movable) w.y += dt * w.vy;
}

bool Engine::kick_drift(double h, bool rest_only) {
  const std::size_t n = p.size();
  if (x0_.size() != n || y0_.size() != n) {  // no list built yet
    kick(h);
    drift();
    if (set.kernel == KernelKind::Fast) pack_particles(p, cl_);
    return false;
  }
  const double dt = set.dt;
  if (has_rigid && rigid.free_y) rigid.vy += h * (rigid.fy - rigid.pressure * box.lx()) / rigid.mass;
  cl_.packed.resize(n);
  const KickDrift q{h,
                    dt,
                    rigid.vx,
                    has_rigid && rigid.free_y ? rigid.vy : 0.0,
                    0.25 * set.skin * set.skin,  // (skin/2)^2
                    p.group.data(),
                    p.fx.data(),
                    p.fy.data(),
                    p.torque.data(),
                    p.inv_mass.data(),
                    p.inv_inertia.data(),
                    x0_.data(),
                    y0_.data(),
                    p.radius.data(),
                    p.vx.data(),
                    p.vy.data(),
                    p.omega.data(),
                    p.x.data(),
                    p.y.data(),
                    cl_.packed.data(),
                    fixed_vx};
  int over = 0;
  if (!rest_only) {
    over = kick_all<true>(q, n);
  } else {  // the rest of a look-ahead: the layers, and the free powders a wall touched
    for (const auto& [b, e] : bound_runs()) over |= kick_range<true>(q, b, e);
    for (const auto& hit : wall_hits_)
      if (ahead_skip_[hit.i] != 0) {
        ahead_skip_[hit.i] = 0;
        over |= kick_range<true>(q, hit.i, hit.i + std::size_t{1});
      }
  }
  for (auto& w : walls) {
    if (!w.movable) continue;
    const double outward = w.top ? 1.0 : -1.0;
    w.vy += h * outward * (w.contact_force - w.pressure * box.lx()) / w.mass;
    if (w.vmax > 0.0) w.vy = std::clamp(w.vy, -w.vmax, w.vmax);
  }
  if (has_rigid) {
    rigid.x_disp += dt * rigid.vx;
    if (rigid.free_y) rigid.y_disp += dt * rigid.vy;
  }
  for (auto& w : walls)
    if (w.movable) w.y += dt * w.vy;
  return set.kernel == KernelKind::Fast && over != 0;
}

void Engine::step(bool look_ahead) {
  const double h = 0.5 * set.dt;
  bool rebuild_now;
  if (ahead_) {  // the free powders' half kick and drift are in the packed lines already
    ahead_ = false;
    rebuild_now = kick_drift(h, true) || ahead_far_ != 0;
    if (rebuild_now) take_packed_state();
  } else {
    rebuild_now = kick_drift(h);
  }
  time += set.dt;
  ++step_count;
  if (rebuild_now) rebuild();
  if (set.kernel == KernelKind::Fast) {
    fused_forces_kick(h, look_ahead);
    return;
  }
  compute_forces(true, true);
  kick(h);
}

void Engine::take_packed_state() {
  const std::size_t n = p.size();
  const PackedParticle* P = cl_.packed.data();
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = P[i].x;
    p.y[i] = P[i].y;
    p.vx[i] = P[i].vx;
    p.vy[i] = P[i].vy;
    p.omega[i] = P[i].w;
  }
}

void Engine::fused_forces_kick(double h, bool look_ahead) {
  // The free powders' second half kick in the force pass, powder by powder (kick(h)'s
  // arithmetic). The wall forces are taken first, from the same half-step state as in
  // compute_forces(), and added after the pass with their own half kick; the gray
  // layer's velocity needs the sum of its forces, so its powders get it afterwards.
  // With look_ahead, the pass also takes the next step's first half kick and drift of
  // every free powder no wall touched (kick_drift's arithmetic); the next step does the
  // others (kick_drift(h, true)).
  const std::size_t n = p.size();
  if (ahead_skip_.size() == n)  // the last pass's marks (kept if its look-ahead was dropped)
    for (const auto& hit : wall_hits_) ahead_skip_[hit.i] = 0;
  wall_forces(&wall_hits_);
  const bool free_y = has_rigid && rigid.free_y;
  HalfKick hk{h, rigid.vx, 0.0, fixed_vx};
  if (look_ahead) {
    if (ahead_skip_.size() != n) ahead_skip_.assign(n, 0);
    for (const auto& hit : wall_hits_) ahead_skip_[hit.i] = 1;
    hk.ahead = true;
    hk.dt = set.dt;
    hk.lim = 0.25 * set.skin * set.skin;  // (skin/2)^2
    hk.skip = ahead_skip_.data();
    hk.x0 = x0_.data();
    hk.y0 = y0_.data();
  }
  int far = 0;
  touching = pair_forces_gather(p, box, cl_, cp, set.dt, true, &hk, true, &far);
  ahead_ = look_ahead;
  ahead_far_ = far;
  for (const auto& [i, f] : wall_hits_) {
    p.fy[i] += f;
    p.vy[i] += h * f * p.inv_mass[i];
  }
  rigid_sums();
  if (free_y) {
    rigid.vy += h * (rigid.fy - rigid.pressure * box.lx()) / rigid.mass;
    for (const std::uint32_t i : rigid_powders()) p.vy[i] = rigid.vy;
  }
  kick_walls(h);
}

void Engine::kick_walls(double h) {
  for (auto& w : walls) {
    if (!w.movable) continue;
    const double outward = w.top ? 1.0 : -1.0;
    w.vy += h * outward * (w.contact_force - w.pressure * box.lx()) / w.mass;
    if (w.vmax > 0.0) w.vy = std::clamp(w.vy, -w.vmax, w.vmax);
  }
}

double Engine::kinetic_energy() const {
  return deterministic_sum<1>(p.size(), [&](std::size_t i, std::array<double, 1>& acc) {
    if (p.group_of(i) != Group::Free) return;
    const double inertia = 1.0 / p.inv_inertia[i];
    acc[0] += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) + 0.5 * inertia * p.omega[i] * p.omega[i];
  })[0];
}

Energies Engine::energies() const {
  Energies e;
  e.kinetic = kinetic_energy();
  // Elastic energy over listed pairs (fast) or all pairs (reference).
  double el = 0.0;
  auto pair_el = [&](std::size_t a, std::size_t b) {
    double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
    dx += box.image_shift_x(dx);
    dy += box.image_shift_y(dy);
    const double r = std::sqrt(dx * dx + dy * dy), sa = p.radius[a] + p.radius[b];
    if (r < sa) {
      const double d = sa - r;
      el += 0.4 * Hertz::k_H(cp.hertz, p.radius[a], p.radius[b]) * d * d * std::sqrt(d);
    }
  };
  if (set.kernel == KernelKind::Fast) {
    for (std::size_t k = 0; k < cl_.size(); ++k) pair_el(cl_.i[k], cl_.j[k]);
  } else {
    for (std::size_t a = 0; a < p.size(); ++a)
      for (std::size_t b = a + 1; b < p.size(); ++b)
        if (!(p.group[a] == p.group[b] && p.group_of(a) != Group::Free)) pair_el(a, b);
  }
  for (const auto& w : walls)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double d = w.top ? p.y[i] + p.radius[i] - w.y : w.y - (p.y[i] - p.radius[i]);
      if (d > 0.0) el += 0.4 * Hertz::k_H_wall(cp.hertz, p.radius[i]) * d * d * std::sqrt(d);
    }
  e.elastic = el;
  return e;
}

std::array<double, 2> Engine::momentum() const {
  return deterministic_sum<2>(p.size(), [&](std::size_t i, std::array<double, 2>& acc) {
    if (p.group_of(i) != Group::Free) return;
    acc[0] += p.mass[i] * p.vx[i];
    acc[1] += p.mass[i] * p.vy[i];
  });
}

}  // namespace crumble
