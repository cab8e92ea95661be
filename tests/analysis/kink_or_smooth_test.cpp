// Sudden or gradual: a kinked measure is told from a smooth one by AICc, with the
// breakpoint where it was put; the polynomial fits give the closed-form residuals.
#include "analysis/kink_or_smooth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

namespace crumble {
namespace {

// The study's Delta grid, 3 seeds each, y = f(Delta) + a fixed small noise.
struct Data {
  std::vector<double> x, y;
  std::map<double, std::vector<double>> by_delta;
};
Data make(const std::function<double(double)>& f, double noise) {
  Data d;
  int i = 0;
  for (const double delta : {0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0})
    for (int s = 0; s < 3; ++s, ++i) {
      const double v = f(delta) + noise * std::sin(7.3 * i + 0.4);
      d.x.push_back(delta);
      d.y.push_back(v);
      d.by_delta[delta].push_back(v);
    }
  return d;
}

TEST(KinkOrSmooth, PolynomialResidualsHaveTheirClosedForms) {
  const std::vector<double> x{0, 1, 2, 3}, sq{0, 1, 4, 9}, cube{1, 2, 9, 28};
  EXPECT_NEAR(polynomial_sse(x, sq, 1), 4.0, 1e-12);  // best line -1 + 3x: residuals +-1
  EXPECT_NEAR(polynomial_sse(x, sq, 2), 0.0, 1e-12);
  EXPECT_NEAR(polynomial_sse(x, cube, 3), 0.0, 1e-10);  // 1 + x^3
  EXPECT_NEAR(polynomial_sse(x, sq, 0), 49.0, 1e-12);   // about the mean 3.5: 12.25 + 6.25 + 0.25 + 30.25
  EXPECT_THROW(polynomial_sse(std::vector<double>{1, 1, 2}, std::vector<double>{0, 0, 0}, 2), std::invalid_argument);
}

TEST(KinkOrSmooth, AKinkIsFoundWhereItIs) {
  // Flat to Delta = 1, then rising at 0.3 per %: noise 0.01.
  const Data d = make([](double x) { return x <= 1.0 ? 1.2 : 1.2 + 0.3 * (x - 1.0); }, 0.01);
  const auto r = kink_or_smooth(d.x, d.y);
  EXPECT_EQ(r.n, 30u);
  EXPECT_NEAR(r.kink.breakpoint, 1.0, 0.05);
  EXPECT_NEAR(r.kink.slope_right, 0.3, 0.01);
  EXPECT_GT(r.delta_aicc, 10.0);
  const auto b = bootstrap_kink(d.by_delta, 200, 7);
  EXPECT_EQ(b.samples, 200u);
  EXPECT_GT(b.kink_share, 0.95);
  EXPECT_LT(b.breakpoint_sd, 0.05);
  EXPECT_LE(b.breakpoint_p16, 1.0);
  EXPECT_GE(b.breakpoint_p84, 0.95);
}

TEST(KinkOrSmooth, ASmoothRiseIsNotCalledAKink) {
  const Data d = make([](double x) { return 1.2 + 0.02 * x * x; }, 0.01);
  const auto r = kink_or_smooth(d.x, d.y);
  EXPECT_LT(r.delta_aicc, 0.0);
  EXPECT_EQ(r.smooth_degree, 2);
  EXPECT_LT(bootstrap_kink(d.by_delta, 200, 7).kink_share, 0.5);
  // A straight line is smooth too, of degree 1.
  const auto l = kink_or_smooth(make([](double x) { return 0.1 + 0.01 * x; }, 0.001).x,
                                make([](double x) { return 0.1 + 0.01 * x; }, 0.001).y);
  EXPECT_EQ(l.smooth_degree, 1);
  EXPECT_LT(l.delta_aicc, 0.0);
}

TEST(KinkOrSmooth, TooFewPointsAreRefused) {
  const std::vector<double> x{0, 1, 2, 3, 0, 1, 2, 3}, y{0, 0, 1, 2, 0, 0, 1, 2};
  EXPECT_THROW(kink_or_smooth(x, y), std::invalid_argument);  // 8 points
  const std::vector<double> x3{0, 1, 2, 0, 1, 2, 0, 1, 2}, y3{0, 0, 1, 0, 0, 1, 0, 0, 1};
  EXPECT_THROW(kink_or_smooth(x3, y3), std::invalid_argument);  // 3 distinct x
}

}  // namespace
}  // namespace crumble
