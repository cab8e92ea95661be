// Setting up and changing the engine by hand: the first pass, list rebuilds with the
// spatial sort, contact parameters, the mirror.
#include "integrate/engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "contact/pair_kernel.hpp"
#include "core/reduce.hpp"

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

void Engine::set_contact(const ContactParams& c) {
  // dmax is tracked under the unloading rule only: switching to it starts each touching
  // contact from its present overlap (or the larger value it still holds).
  const bool start_dmax = cp.branch != BranchRule::Unloading && c.branch == BranchRule::Unloading;
  const HertzParams old_hertz = cp.hertz;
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
  // k_H depends on the material only: a change of chi alone (the settle's ramp, every
  // step) recomputes the pulls from the k_H kept, the same bits.
  const bool same_material = c.hertz.E == old_hertz.E && c.hertz.nu == old_hertz.nu;
  const double kh_material = Hertz::material(cp.hertz);
  const std::size_t np = cl_.size();
  const std::uint32_t* __restrict I = cl_.i.data();
  const std::uint32_t* __restrict J = cl_.j.data();
  const double* __restrict R = p.radius.data();
  double* __restrict KH = cl_.kh.data();
  double* __restrict PULL = cl_.pull.data();
  const double chi = cp.chi;
#pragma omp parallel for schedule(static) if (np > parallel_min)
  for (std::size_t k = 0; k < np; ++k) {
    const double ai = R[I[k]], aj = R[J[k]];
    if (!same_material) KH[k] = Hertz::k_H(kh_material, ai, aj);
    PULL[k] = chi > 0.0 ? PaperAdhesion::pull(KH[k], PaperAdhesion::d0(chi, ai, aj)) : 0.0;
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

}  // namespace crumble
