#include "analysis/breakpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace crumble {
namespace {

double kink(double x, double b) { return x < b ? 0.1 : 0.1 + 0.05 * (x - b); }

TEST(AnalysisBreakpoint, RecoversAKinkUnderSmallNoise) {
  // S_f-like data: flat 0.1 below Delta = 1, slope 0.05 above (eq. 5 shape), with a
  // deterministic +-0.002 perturbation.
  std::vector<double> x, y;
  for (int i = 0; i <= 30; ++i) {
    x.push_back(0.1 * i);
    y.push_back(kink(x.back(), 1.0) + 0.002 * std::sin(7.3 * i + 0.4));
  }
  const auto f = fit_breakpoint(x, y);
  EXPECT_NEAR(f.breakpoint, 1.0, 0.05);
  EXPECT_NEAR(f.slope_left, 0.0, 0.005);
  EXPECT_NEAR(f.slope_right, 0.05, 0.005);
  EXPECT_NEAR(f.y_break, 0.1, 0.003);
  EXPECT_LT(f.rms, 0.002);
}

TEST(AnalysisBreakpoint, ExactBetweenDataPoints) {
  // Noise-free, breakpoint 1.03 between the samples 1.0 and 1.1; order shuffled.
  std::vector<double> x, y;
  for (int i = 0; i <= 30; ++i) {
    const int k = (i * 7) % 31;
    x.push_back(0.1 * k);
    y.push_back(kink(x.back(), 1.03));
  }
  const auto f = fit_breakpoint(x, y);
  EXPECT_NEAR(f.breakpoint, 1.03, 1e-9);
  EXPECT_NEAR(f.slope_left, 0.0, 1e-9);
  EXPECT_NEAR(f.slope_right, 0.05, 1e-9);
  EXPECT_NEAR(f.intercept, 0.1, 1e-9);
  EXPECT_LT(f.sse, 1e-20);
}

TEST(AnalysisBreakpoint, ExactAtADataPoint) {
  std::vector<double> x, y;
  for (int i = 0; i <= 20; ++i) x.push_back(0.25 * i), y.push_back(i <= 8 ? 2.0 - 0.5 * 0.25 * i : 1.0 + 0.25 * (i - 8));
  const auto f = fit_breakpoint(x, y);
  EXPECT_NEAR(f.breakpoint, 2.0, 1e-9);
  EXPECT_NEAR(f.slope_left, -0.5, 1e-9);
  EXPECT_NEAR(f.slope_right, 1.0, 1e-9);
  EXPECT_NEAR(f.y_break, 1.0, 1e-9);
  EXPECT_NEAR(f.intercept, 2.0, 1e-9);
}

TEST(AnalysisBreakpoint, TooFewPointsThrow) {
  EXPECT_THROW(fit_breakpoint(std::vector<double>{0, 1}, std::vector<double>{0, 1}), std::invalid_argument);
  EXPECT_THROW(fit_breakpoint(std::vector<double>{0, 1, 2}, std::vector<double>{0, 1}), std::invalid_argument);
  BreakpointOptions o;
  o.min_side = 3;
  EXPECT_THROW(fit_breakpoint(std::vector<double>{0, 1, 2, 3}, std::vector<double>{0, 1, 2, 3}, o),
               std::invalid_argument);
  // Three distinct x: the fit passes through all of them.
  const auto f = fit_breakpoint(std::vector<double>{0, 1, 2}, std::vector<double>{0, 1, 0});
  EXPECT_NEAR(f.breakpoint, 1.0, 1e-12);
  EXPECT_NEAR(f.sse, 0.0, 1e-24);
}

}  // namespace
}  // namespace crumble
