#include "analysis/nearest_spacing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace crumble {

double median_nearest_spacing(std::span<const double> x, std::span<const double> y, const Domain& d,
                              bool periodic_x) {
  if (x.size() != y.size()) throw std::invalid_argument("median_nearest_spacing: x and y differ in length");
  d.validate();
  const std::size_t n = x.size();
  if (n < 2) return 0.0;
  const double w = d.width(), h = d.height();
  // About two points per cell; cells tile the width exactly so the wrap is a column shift.
  const double target = std::sqrt(2.0 * d.area() / static_cast<double>(n));
  const int ncx = std::clamp(static_cast<int>(w / target), 1, 1 << 14);
  const int ncy = std::clamp(static_cast<int>(h / target), 1, 1 << 14);
  const double cw = w / ncx, ch = h / ncy;
  auto col = [&](double xi) { return std::clamp(static_cast<int>(std::floor((xi - d.x0) / cw)), 0, ncx - 1); };
  auto row = [&](double yi) { return std::clamp(static_cast<int>(std::floor((yi - d.y0) / ch)), 0, ncy - 1); };

  std::vector<double> px(n), py(n);
  std::vector<int> cell(n);
  std::vector<std::size_t> start(static_cast<std::size_t>(ncx) * ncy + 1, 0), items(n);
  for (std::size_t i = 0; i < n; ++i) {
    px[i] = periodic_x ? d.x0 + (x[i] - d.x0) - w * std::floor((x[i] - d.x0) / w) : x[i];
    py[i] = y[i];
    cell[i] = row(py[i]) * ncx + col(px[i]);
    ++start[cell[i] + 1];
  }
  for (std::size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) items[fill[cell[i]]++] = i;
  }

  std::vector<double> nn(n);
  const double ring_step = std::min(cw, ch);
  const int max_ring = std::max(ncx, ncy);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const int ci = cell[i] % ncx, cj = cell[i] / ncx;
    double best2 = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= max_ring; ++r) {
      // Visit the cells on the square ring at Chebyshev distance r.
      for (int dj = -r; dj <= r; ++dj) {
        const int j = cj + dj;
        if (j < 0 || j >= ncy) continue;
        // Whole rows at the top and bottom of the ring, the two end cells in between.
        const int step = (dj == -r || dj == r) ? 1 : 2 * r;
        for (int di = -r; di <= r; di += step) {
          int c = ci + di;
          if (periodic_x) c = ((c % ncx) + ncx) % ncx;
          else if (c < 0 || c >= ncx) continue;
          const std::size_t cc = static_cast<std::size_t>(j) * ncx + c;
          for (std::size_t k = start[cc]; k < start[cc + 1]; ++k) {
            const std::size_t m = items[k];
            if (m == i) continue;
            double dx = px[m] - px[i];
            if (periodic_x) dx -= w * std::nearbyint(dx / w);
            const double dy = py[m] - py[i];
            best2 = std::min(best2, dx * dx + dy * dy);
          }
        }
      }
      // Every point beyond ring r is at least r cell sizes away.
      const double reach = r * ring_step;
      if (best2 <= reach * reach) break;
    }
    nn[i] = std::sqrt(best2);
  }
  const auto mid = nn.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(nn.begin(), mid, nn.end());
  if (n % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(nn.begin(), mid);
  return 0.5 * (lower + upper);
}

}  // namespace crumble
