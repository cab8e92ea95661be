// Read-only measures of the state: touching pairs, contact virial and counts, the
// blow-up check, energies and momentum.
#include "integrate/engine.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/reduce.hpp"

namespace crumble {

std::vector<std::pair<std::int64_t, std::int64_t>> Engine::touching_pairs() const {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  for (std::size_t k = 0; k < cl_.size(); ++k)
    if (cl_.touching[k]) out.push_back(std::minmax(p.id[cl_.i[k]], p.id[cl_.j[k]]));
  std::sort(out.begin(), out.end());
  return out;
}

std::array<double, 3> Engine::contact_virial() const {
  if (set.kernel != KernelKind::Fast) return ref_.virial;
  // Pairs not touching carry a force of +-0 (the kernel's select): their terms +-0 leave
  // every partial sum as it was (a sum that starts at +0.0 is never -0.0), so no branch
  // on touching, which a packing's mix of pairs mispredicts.
  const std::uint32_t* __restrict I = cl_.i.data();
  const std::uint32_t* __restrict J = cl_.j.data();
  const std::int8_t* __restrict IMX = cl_.imx.data();
  const std::int8_t* __restrict IMY = cl_.imy.data();
  const double* __restrict FX = cl_.fx.data();  // force on i
  const double* __restrict FY = cl_.fy.data();
  const double* __restrict X = p.x.data();
  const double* __restrict Y = p.y.data();
  const double lx = box.lx(), ly = box.ly();
  return deterministic_sum<3>(cl_.size(), [&](std::size_t k, std::array<double, 3>& acc) {
    const std::size_t a = I[k], b = J[k];
    const double dx = X[b] + IMX[k] * lx - X[a], dy = Y[b] + IMY[k] * ly - Y[a];
    acc[0] -= dx * FX[k];
    acc[1] -= dy * FY[k];
    acc[2] -= dx * FY[k];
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
