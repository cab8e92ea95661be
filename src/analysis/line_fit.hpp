#pragma once
// Ordinary least-squares straight line y = intercept + slope x, with R^2 and the
// residual sum of squares. Used for the box-counting slope (D_f) and the segments
// of the S_f(Delta) fit.
#include <cstddef>
#include <span>

namespace crumble {

struct LineFit {
  double slope = 0, intercept = 0;
  double r2 = 1;   // coefficient of determination; 1 when y is constant (exact fit)
  double sse = 0;  // sum of squared residuals
  std::size_t n = 0;
};

// Needs at least two distinct x values (throws std::invalid_argument otherwise).
LineFit fit_line(std::span<const double> x, std::span<const double> y);

}  // namespace crumble
