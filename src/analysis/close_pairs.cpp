#include "analysis/close_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace crumble {

std::vector<std::pair<std::uint32_t, std::uint32_t>> close_pairs(std::span<const double> x, std::span<const double> y,
                                                                 double xlo, double xhi, double reach,
                                                                 std::span<const std::uint8_t> include) {
  const std::size_t n = x.size();
  const double lx = xhi - xlo;
  if (y.size() != n || (!include.empty() && include.size() != n))
    throw std::invalid_argument("close_pairs: x, y (and include) need one value per powder");
  if (!(reach > 0) || !(lx > 0) || reach > 0.5 * lx)
    throw std::invalid_argument("close_pairs: the reach must be positive and at most half the width");
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  if (n == 0) return out;
  auto in = [&](std::size_t i) { return include.empty() || include[i] != 0; };
  double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
  for (std::size_t i = 0; i < n; ++i) ylo = std::min(ylo, y[i]), yhi = std::max(yhi, y[i]);
  // Cells at least `reach` wide: a pair lies in neighbouring cells.
  const int cx = std::max(1, static_cast<int>(lx / reach));
  const int cy = std::max(1, std::min(static_cast<int>((yhi - ylo) / reach), 1 << 20));
  const double wx = lx / cx, wy = std::max((yhi - ylo) / cy, reach);
  auto col = [&](double v) {
    const double w = v - lx * std::floor((v - xlo) / lx);
    return std::clamp(static_cast<int>((w - xlo) / wx), 0, cx - 1);
  };
  auto row = [&](double v) { return std::clamp(static_cast<int>((v - ylo) / wy), 0, cy - 1); };
  std::vector<std::vector<std::uint32_t>> cell(static_cast<std::size_t>(cx) * static_cast<std::size_t>(cy));
  for (std::size_t i = 0; i < n; ++i)
    if (in(i)) cell[static_cast<std::size_t>(row(y[i])) * cx + col(x[i])].push_back(static_cast<std::uint32_t>(i));
  const double r2 = reach * reach;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in(i)) continue;
    const int ci = col(x[i]), ri = row(y[i]);
    int cols[3] = {ci, (ci + cx - 1) % cx, (ci + 1) % cx};
    const int ncol = cx >= 3 ? 3 : cx;  // fewer than three columns: each once
    if (cx == 2) cols[1] = 1 - ci;
    for (int dr = -1; dr <= 1; ++dr) {
      const int r = ri + dr;
      if (r < 0 || r >= cy) continue;
      for (int k = 0; k < ncol; ++k)
        for (const std::uint32_t j : cell[static_cast<std::size_t>(r) * cx + cols[k]]) {
          if (j <= i) continue;
          double dx = x[j] - x[i];
          dx -= lx * std::nearbyint(dx / lx);
          const double dy = y[j] - y[i];
          if (dx * dx + dy * dy < r2) out.emplace_back(static_cast<std::uint32_t>(i), j);
        }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_pairs(std::span<const double> x,
                                                                       std::span<const double> y,
                                                                       std::span<const double> radius, double xlo,
                                                                       double xhi) {
  if (radius.size() != x.size()) throw std::invalid_argument("overlapping_pairs: one radius per powder");
  if (x.empty()) return {};
  const double amax = *std::max_element(radius.begin(), radius.end());
  const double lx = xhi - xlo;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const auto& [i, j] : close_pairs(x, y, xlo, xhi, std::min(2.0 * amax, 0.5 * lx))) {
    double dx = x[j] - x[i];
    dx -= lx * std::nearbyint(dx / lx);
    const double dy = y[j] - y[i], s = radius[i] + radius[j];
    if (dx * dx + dy * dy < s * s) out.emplace_back(i, j);
  }
  return out;
}

}  // namespace crumble
