// One velocity Verlet step: the half kick and drift, the rebuild check, the force pass
// (fused with the second half kick on the fast kernel) and the look-ahead.
#include "integrate/engine.hpp"

#include <algorithm>
#include <cstddef>

#include "contact/kick.hpp"
#include "contact/pair_kernel.hpp"
#include "core/reduce.hpp"

namespace crumble {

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

}  // namespace crumble
