#include "analysis/nearest_spacing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace crumble {
namespace {

TEST(AnalysisNearestSpacing, SquareGridAndPeriodicNeighbours) {
  std::vector<double> x, y;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 40; ++j) x.push_back(0.02 * i + 0.01), y.push_back(0.025 * j + 0.0125);
  EXPECT_NEAR(median_nearest_spacing(x, y, Domain{0, 1, 0, 1}, false), 0.02, 1e-12);
  // Two points near opposite x edges are neighbours only through the wrap.
  const std::vector<double> px{0.01, 0.98, 0.5}, py{0.5, 0.5, 0.9};
  const Domain d{0, 1, 0, 1};
  EXPECT_NEAR(median_nearest_spacing(px, py, d, true), 0.03, 1e-12);
  EXPECT_NEAR(median_nearest_spacing(px, py, d, false), std::hypot(0.48, 0.4), 1e-12);
  EXPECT_EQ(median_nearest_spacing(std::vector<double>{0.5}, std::vector<double>{0.5}, d, true), 0.0);
}

}  // namespace
}  // namespace crumble
