#include "analysis/local_free_area.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace crumble {

std::vector<double> local_free_area(const Tessellation& t, std::span<const double> radius) {
  if (radius.size() != t.size()) throw std::invalid_argument("local_free_area: one radius per cell needed");
  std::vector<double> s(t.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t.area[i] > 0) s[i] = (t.area[i] - std::numbers::pi * radius[i] * radius[i]) / t.area[i];  // eq. (4), one cell
  return s;
}

LocalFreeAreaStats local_free_area_stats(std::span<const double> s, std::span<const std::uint8_t> include,
                                         std::span<const std::uint8_t> crack, const LocalFreeAreaOptions& o) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (include.size() != s.size() || (!crack.empty() && crack.size() != s.size()))
    throw std::invalid_argument("local_free_area_stats: s, include, crack of different lengths");
  std::vector<double> v;
  std::vector<std::uint8_t> c;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (include[i] && std::isfinite(s[i])) {
      v.push_back(s[i]);
      c.push_back(crack.empty() ? 0 : (crack[i] ? 1 : 0));
    }
  LocalFreeAreaStats r;
  r.powders = v.size();
  r.crack_powders = static_cast<std::size_t>(std::count(c.begin(), c.end(), 1));
  if (v.empty()) {
    r.mean = r.sd = r.large_hole_fraction = r.crack_mean = r.crack_rank_correlation = nan;
    return r;
  }
  const double n = static_cast<double>(v.size());
  r.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  double ss = 0, holes = 0, crack_sum = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    ss += (v[k] - r.mean) * (v[k] - r.mean);
    holes += v[k] > o.large_hole ? 1 : 0;
    crack_sum += c[k] ? v[k] : 0.0;
  }
  r.sd = v.size() > 1 ? std::sqrt(ss / (n - 1)) : nan;
  r.large_hole_fraction = holes / n;
  r.crack_mean = r.crack_powders ? crack_sum / static_cast<double>(r.crack_powders) : nan;
  if (r.crack_powders == 0 || r.crack_powders == v.size()) {
    r.crack_rank_correlation = nan;
    return r;
  }
  // Mid-ranks of s; the flag's ranks are an affine map of the flag, so Pearson's r of
  // (rank s, flag) is Spearman's rho.
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t a = 0; a < order.size();) {
    std::size_t b = a;
    while (b + 1 < order.size() && v[order[b + 1]] == v[order[a]]) ++b;
    for (std::size_t k = a; k <= b; ++k) rank[order[k]] = 0.5 * static_cast<double>(a + b) + 1.0;
    a = b + 1;
  }
  const double mr = (n + 1) / 2, mc = static_cast<double>(r.crack_powders) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double dx = rank[k] - mr, dy = c[k] - mc;
    sxy += dx * dy, sxx += dx * dx, syy += dy * dy;
  }
  r.crack_rank_correlation = sxx > 0 ? sxy / std::sqrt(sxx * syy) : nan;
  return r;
}

}  // namespace crumble
