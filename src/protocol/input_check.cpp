#include "protocol/input_check.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <fmt/format.h>

#include "core/parameters.hpp"

namespace crumble {

namespace {
[[noreturn]] void refuse(const PlacementRules& r, const std::string& what) {
  throw ConfigError(what + (r.hint.empty() ? "" : "; " + r.hint));
}
}  // namespace

void check_placement(const Particles& p, const Box& box, const PlacementRules& r) {
  const std::size_t n = p.size();
  if (n == 0) return;
  const double lx = box.lx(), ly = box.ly();
  // 1. Area: discs cannot fill more than the box.
  double area = 0.0;
  for (double a : p.radius) area += M_PI * a * a;
  if (!(area <= lx * ly))
    refuse(r, fmt::format("the {} powders cannot fit the box: their discs cover {:.4g} m^2, {:.3g} times the box's "
                          "{:.4g} m^2 ({:.4g} x {:.4g} m)",
                          n, area, area / (lx * ly), lx * ly, lx, ly));
  const double amax = *std::max_element(p.radius.begin(), p.radius.end());
  // 2. Width: the neighbour search needs the box at least twice the interaction range.
  const double range = 2.0 * (2.0 * amax + r.skin);
  if (lx < range)
    refuse(r, fmt::format("box.x width {:.4g} m is below twice the interaction range ({:.4g} m: two largest diameters "
                          "plus the skin)", lx, range));
  if (!r.closed_y && ly < range)
    refuse(r, fmt::format("box.y height {:.4g} m of the periodic box is below twice the interaction range ({:.4g} m)",
                          ly, range));
  // 3. Closed box: centres inside, discs cutting into a wall by at most max_overlap a_i.
  if (r.closed_y)
    for (std::size_t i = 0; i < n; ++i) {
      const double a = p.radius[i], y = p.y[i];
      if (!(y > box.ylo && y < box.yhi))
        refuse(r, fmt::format("{}: powder at y = {:.6g} m lies outside the box closed by walls at y = {:.6g} and {:.6g} m",
                              r.name(i), y, box.ylo, box.yhi));
      const double cut = std::max(a - (y - box.ylo), a - (box.yhi - y));
      if (cut > r.max_overlap * a)
        refuse(r, fmt::format("{}: powder at y = {:.6g} m with radius {:.4g} m cuts {:.3g} of its radius into the {} "
                              "wall (y = {:.6g} m); allowed: {}",
                              r.name(i), y, a, cut / a, a - (y - box.ylo) > a - (box.yhi - y) ? "bottom" : "top",
                              a - (y - box.ylo) > a - (box.yhi - y) ? box.ylo : box.yhi, r.limit_name));
    }
  // 4. Pairs, on a cell grid of cells >= 2 a_max (at most ~4 n cells).
  const double cell = 2.0 * amax;
  const double cap = 2.0 * std::sqrt(static_cast<double>(n)) + 4.0;
  const int ncx = static_cast<int>(std::clamp(std::floor(lx / cell), 1.0, cap));
  const int ncy = static_cast<int>(std::clamp(std::floor(ly / cell), 1.0, cap));
  // Cell of a fraction u of the box (any double, NaN included, maps to a valid cell).
  auto bin = [](double u, int nc) {
    const double v = u >= 0.0 ? (u <= 1.0 ? u : 1.0) : 0.0;
    return std::min(static_cast<int>(v * nc), nc - 1);
  };
  auto cx_of = [&](double x) { return bin((box.wrap_x(x) - box.xlo) / lx, ncx); };
  auto cy_of = [&](double y) { return bin(((box.periodic_y ? box.wrap_y(y) : y) - box.ylo) / ly, ncy); };
  std::vector<std::size_t> start(static_cast<std::size_t>(ncx) * ncy + 1, 0), order(n);
  std::vector<std::size_t> cell_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of[i] = static_cast<std::size_t>(cy_of(p.y[i])) * ncx + static_cast<std::size_t>(cx_of(p.x[i]));
    ++start[cell_of[i] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = i;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = static_cast<int>(cell_of[i] % ncx), cy = static_cast<int>(cell_of[i] / ncx);
    std::vector<std::size_t> near;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int x = cx + dx, y = cy + dy;
        x = (x % ncx + ncx) % ncx;
        if (box.periodic_y) y = (y % ncy + ncy) % ncy;
        else if (y < 0 || y >= ncy) continue;
        near.push_back(static_cast<std::size_t>(y) * ncx + static_cast<std::size_t>(x));
      }
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    for (std::size_t c : near)
      for (std::size_t t = start[c]; t < start[c + 1]; ++t) {
        const std::size_t j = order[t];
        if (j <= i) continue;
        double ddx = p.x[j] - p.x[i], ddy = p.y[j] - p.y[i];
        ddx += box.image_shift_x(ddx);
        ddy += box.image_shift_y(ddy);
        const double sa = p.radius[i] + p.radius[j];
        const double d = sa - std::sqrt(ddx * ddx + ddy * ddy);
        if (d > r.max_overlap * sa)
          refuse(r, fmt::format("{}: powder at ({:.6g}, {:.6g}) m overlaps the powder of {} at ({:.6g}, {:.6g}) m by "
                                "{:.3g} of a_i + a_j{}; allowed: {}",
                                r.name(i), p.x[i], p.y[i], r.name(j), p.x[j], p.y[j], d / sa,
                                d >= sa * (1.0 - 1e-12) ? " (the same place)" : "", r.limit_name));
      }
  }
}

}  // namespace crumble
