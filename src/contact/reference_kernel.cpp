#include "contact/reference_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace crumble {

std::size_t ReferenceKernel::compute(Particles& p, const Box& box, const ContactParams& cp, double dt) {
  const std::size_t n = p.size();
  for (std::size_t a = 0; a < n; ++a) p.fx[a] = p.fy[a] = p.torque[a] = 0.0;
  std::map<std::pair<std::int64_t, std::int64_t>, ContactHistory> next;
  std::size_t count = 0;
  virial = {};
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (p.group[a] == p.group[b] && p.group_of(a) != Group::Free) continue;
      double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
      dx += box.image_shift_x(dx);
      dy += box.image_shift_y(dy);
      const double r = std::sqrt(dx * dx + dy * dy);
      const double sa = p.radius[a] + p.radius[b];
      if (r >= sa) continue;
      ++count;
      const double nx = dx / r, ny = dy / r;
      const double dvx = p.vx[b] - p.vx[a], dvy = p.vy[b] - p.vy[a];
      PairKinematics kin{sa - r, -(dvx * nx + dvy * ny),
                         (dvy * nx - dvx * ny) - (p.omega[a] * p.radius[a] + p.omega[b] * p.radius[b])};
      const auto key = std::minmax(p.id[a], p.id[b]);
      ContactHistory h{};
      if (auto it = history.find(key); it != history.end()) h = it->second;
      const double kH = Hertz::k_H(cp.hertz, p.radius[a], p.radius[b]);
      const double pull = cp.chi > 0.0 ? PaperAdhesion::pull(kH, PaperAdhesion::d0(cp.chi, p.radius[a], p.radius[b])) : 0.0;
      const PairForce f = cp.chi > 0.0 ? ContactLaw<PaperAdhesion>::eval(cp, kH, pull, kin, dt, h)
                                       : ContactLaw<NoAdhesion>::eval(cp, kH, pull, kin, dt, h);
      next[key] = h;
      const double fx = -f.fn * nx - f.fs * ny, fy = -f.fn * ny + f.fs * nx;
      p.fx[a] += fx;
      p.fy[a] += fy;
      p.fx[b] -= fx;
      p.fy[b] -= fy;
      virial[0] -= dx * fx;
      virial[1] -= dy * fy;
      virial[2] -= dx * fy;
      p.torque[a] += p.radius[a] * f.fs;
      p.torque[b] += p.radius[b] * f.fs;
    }
  }
  history.swap(next);
  return count;
}

}  // namespace crumble
