#include "analysis/kink_or_smooth.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

namespace crumble {

namespace {
double aicc(double sse, std::size_t n, int params) {
  const double K = params + 1.0, N = static_cast<double>(n);
  // An exact fit (sse 0) is floored far below any noise so that ln stays finite.
  return N * std::log(std::max(sse, 1e-300) / N) + 2.0 * K + 2.0 * K * (K + 1.0) / (N - K - 1.0);
}

std::size_t distinct(std::span<const double> x) { return std::set<double>(x.begin(), x.end()).size(); }
}  // namespace

double polynomial_sse(std::span<const double> x, std::span<const double> y, int degree) {
  if (degree < 0 || degree > 3) throw std::invalid_argument("polynomial_sse: degree must be 0..3");
  if (x.size() != y.size()) throw std::invalid_argument("polynomial_sse: x and y differ in length");
  if (distinct(x) < static_cast<std::size_t>(degree) + 1)
    throw std::invalid_argument("polynomial_sse: needs degree + 1 distinct x values");
  // Centred and scaled x keeps the normal equations well conditioned.
  double lo = x[0], hi = x[0], mx = 0;
  for (const double v : x) lo = std::min(lo, v), hi = std::max(hi, v), mx += v;
  mx /= static_cast<double>(x.size());
  const double s = hi > lo ? 2.0 / (hi - lo) : 1.0;
  const int m = degree + 1;
  std::array<std::array<double, 5>, 4> a{};  // augmented normal equations
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::array<double, 4> b{1.0, 0.0, 0.0, 0.0};
    const double t = (x[i] - mx) * s;
    for (int k = 1; k < m; ++k) b[k] = b[k - 1] * t;
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c < m; ++c) a[r][c] += b[r] * b[c];
      a[r][m] += b[r] * y[i];
    }
  }
  for (int c = 0; c < m; ++c) {  // Gaussian elimination with partial pivoting
    int p = c;
    for (int r = c + 1; r < m; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[p][c])) p = r;
    std::swap(a[c], a[p]);
    for (int r = c + 1; r < m; ++r) {
      const double f = a[r][c] / a[c][c];
      for (int k = c; k <= m; ++k) a[r][k] -= f * a[c][k];
    }
  }
  std::array<double, 4> coef{};
  for (int r = m - 1; r >= 0; --r) {
    double v = a[r][m];
    for (int k = r + 1; k < m; ++k) v -= a[r][k] * coef[k];
    coef[r] = v / a[r][r];
  }
  double sse = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = (x[i] - mx) * s;
    double f = 0, p = 1;
    for (int k = 0; k < m; ++k, p *= t) f += coef[k] * p;
    sse += (y[i] - f) * (y[i] - f);
  }
  return sse;
}

KinkOrSmooth kink_or_smooth(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("kink_or_smooth: x and y differ in length");
  if (distinct(x) < 4 || x.size() < 9)
    throw std::invalid_argument("kink_or_smooth: needs at least 4 distinct x and 9 points, got " +
                                std::to_string(distinct(x)) + " and " + std::to_string(x.size()));
  KinkOrSmooth r;
  r.n = x.size();
  r.kink = fit_breakpoint(x, y);  // throws on non-finite values
  r.kink_aicc = aicc(r.kink.sse, r.n, 4);
  r.smooth_aicc = INFINITY;
  for (int d = 1; d <= 3; ++d) {
    const double a = aicc(polynomial_sse(x, y, d), r.n, d + 1);
    if (a < r.smooth_aicc) r.smooth_aicc = a, r.smooth_degree = d;
  }
  r.delta_aicc = r.smooth_aicc - r.kink_aicc;
  return r;
}

KinkBootstrap bootstrap_kink(const std::map<double, std::vector<double>>& by_delta, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  KinkBootstrap b;
  std::vector<double> x, y, bps;
  std::size_t kink = 0;
  for (int s = 0; s < samples; ++s) {
    x.clear();
    y.clear();
    for (const auto& [d, v] : by_delta) {
      std::uniform_int_distribution<std::size_t> pick(0, v.size() - 1);
      for (std::size_t k = 0; k < v.size(); ++k) x.push_back(d), y.push_back(v[pick(rng)]);
    }
    const KinkOrSmooth r = kink_or_smooth(x, y);
    kink += r.delta_aicc > 0 ? 1 : 0;
    bps.push_back(r.kink.breakpoint);
  }
  b.samples = bps.size();
  if (bps.empty()) return b;
  b.kink_share = static_cast<double>(kink) / static_cast<double>(bps.size());
  for (const double v : bps) b.breakpoint_mean += v;
  b.breakpoint_mean /= static_cast<double>(bps.size());
  for (const double v : bps) b.breakpoint_sd += (v - b.breakpoint_mean) * (v - b.breakpoint_mean);
  b.breakpoint_sd = bps.size() > 1 ? std::sqrt(b.breakpoint_sd / static_cast<double>(bps.size() - 1)) : 0.0;
  std::sort(bps.begin(), bps.end());
  auto pct = [&](double q) { return bps[static_cast<std::size_t>(q * static_cast<double>(bps.size() - 1))]; };
  b.breakpoint_p16 = pct(0.16);
  b.breakpoint_p84 = pct(0.84);
  return b;
}

}  // namespace crumble
