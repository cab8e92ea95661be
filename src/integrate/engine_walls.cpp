// The walls and the layers: wall forces on the powders near them, the walls' kick, the
// gray layer's mass and force sums, and the index lists of the layers' powders.
#include "integrate/engine.hpp"

#include <algorithm>
#include <cmath>

#include "contact/contact_law.hpp"

namespace crumble {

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

void Engine::kick_walls(double h) {
  for (auto& w : walls) {
    if (!w.movable) continue;
    const double outward = w.top ? 1.0 : -1.0;
    w.vy += h * outward * (w.contact_force - w.pressure * box.lx()) / w.mass;
    if (w.vmax > 0.0) w.vy = std::clamp(w.vy, -w.vmax, w.vmax);
  }
}

}  // namespace crumble
