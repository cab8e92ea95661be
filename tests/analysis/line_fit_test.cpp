#include "analysis/line_fit.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace crumble {
namespace {

TEST(AnalysisLineFit, ExactAndNoisyLines) {
  const std::vector<double> x{1, 2, 3, 4}, y{3, 5, 7, 9};
  const auto f = fit_line(x, y);
  EXPECT_NEAR(f.slope, 2.0, 1e-14);
  EXPECT_NEAR(f.intercept, 1.0, 1e-14);
  EXPECT_NEAR(f.r2, 1.0, 1e-14);
  // By hand: sxx = 5, sxy = 3, syy = 5 about the means (2.5, 2.5): slope 0.6,
  // intercept 1, sse = syy - slope sxy = 3.2, r2 = 1 - 3.2 / 5 = 0.36.
  const std::vector<double> yn{2, 1, 4, 3};
  const auto g = fit_line(x, yn);
  EXPECT_NEAR(g.slope, 0.6, 1e-14);
  EXPECT_NEAR(g.intercept, 1.0, 1e-14);
  EXPECT_NEAR(g.sse, 3.2, 1e-14);
  EXPECT_NEAR(g.r2, 0.36, 1e-14);
  EXPECT_THROW(fit_line(std::vector<double>{1, 1}, std::vector<double>{0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace crumble
