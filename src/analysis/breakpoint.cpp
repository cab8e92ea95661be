#include "analysis/breakpoint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/line_fit.hpp"

namespace crumble {

namespace {

// Least squares with the hinge fixed at b, basis {1, min(0, x-b), max(0, x-b)}. The
// two hinge columns are orthogonal, so the 3x3 normal equations reduce to one
// scalar equation for y_break.
BreakpointFit fit_fixed(const std::vector<double>& x, const std::vector<double>& y, double b) {
  double n = 0, su = 0, suu = 0, sv = 0, svv = 0, sy = 0, suy = 0, svy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double u = std::min(0.0, x[i] - b), v = std::max(0.0, x[i] - b);
    n += 1, su += u, suu += u * u, sv += v, svv += v * v, sy += y[i], suy += u * y[i], svy += v * y[i];
  }
  BreakpointFit f;
  f.breakpoint = b;
  const double den = n - su * su / suu - sv * sv / svv;
  f.y_break = (sy - su * suy / suu - sv * svy / svv) / den;
  f.slope_left = (suy - f.y_break * su) / suu;
  f.slope_right = (svy - f.y_break * sv) / svv;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double s = x[i] <= b ? f.slope_left : f.slope_right;
    const double r = y[i] - (f.y_break + s * (x[i] - b));
    f.sse += r * r;
  }
  return f;
}

}  // namespace

BreakpointFit fit_breakpoint(std::span<const double> xs, std::span<const double> ys, const BreakpointOptions& o) {
  if (xs.size() != ys.size()) throw std::invalid_argument("fit_breakpoint: x and y differ in length");
  if (o.min_side < 2) throw std::invalid_argument("fit_breakpoint: min_side must be >= 2");
  for (std::size_t i = 0; i < xs.size(); ++i)
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i]))
      throw std::invalid_argument("fit_breakpoint: point " + std::to_string(i) + " is not finite");
  std::vector<std::size_t> order(xs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return xs[a] < xs[b]; });
  std::vector<double> x, y, xd;
  std::vector<std::size_t> first_of;  // first sorted point with x == xd[k]
  for (std::size_t i : order) {
    if (xd.empty() || xs[i] != xd.back()) xd.push_back(xs[i]), first_of.push_back(x.size());
    x.push_back(xs[i]), y.push_back(ys[i]);
  }
  first_of.push_back(x.size());
  const std::size_t m = xd.size(), side = static_cast<std::size_t>(o.min_side);
  if (m < 2 * side - 1)
    throw std::invalid_argument("fit_breakpoint: needs at least " + std::to_string(2 * side - 1) +
                                " distinct x values, got " + std::to_string(m));

  BreakpointFit best;
  best.sse = std::numeric_limits<double>::infinity();
  auto offer = [&](const BreakpointFit& f) {
    if (f.sse < best.sse || (f.sse == best.sse && f.breakpoint < best.breakpoint)) best = f;
  };
  for (std::size_t k = side - 1; k + side <= m; ++k) {
    // Breakpoint at the data value xd[k].
    offer(fit_fixed(x, y, xd[k]));
    // Breakpoint strictly inside (xd[k], xd[k+1]): two free lines meeting there.
    if (k + 1 + side > m) continue;
    const std::size_t split = first_of[k + 1];
    const std::span<const double> xl(x.data(), split), yl(y.data(), split);
    const std::span<const double> xr(x.data() + split, x.size() - split), yr(y.data() + split, y.size() - split);
    const LineFit l = fit_line(xl, yl), r = fit_line(xr, yr);
    if (l.slope == r.slope) continue;
    const double b = (r.intercept - l.intercept) / (l.slope - r.slope);
    if (!(b > xd[k] && b < xd[k + 1])) continue;
    BreakpointFit f;
    f.breakpoint = b;
    f.y_break = l.intercept + l.slope * b;
    f.slope_left = l.slope, f.slope_right = r.slope;
    f.sse = l.sse + r.sse;
    offer(f);
  }
  best.intercept = best.y_break - best.slope_left * best.breakpoint;
  best.rms = std::sqrt(best.sse / static_cast<double>(x.size()));
  return best;
}

}  // namespace crumble
