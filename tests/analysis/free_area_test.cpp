#include "analysis/free_area.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace crumble {
namespace {

TEST(AnalysisFreeArea, HexagonalCrystalOfTouchingDiscs) {
  // nx x ny touching discs of radius a on a triangular lattice in a periodic cell
  // 2 a nx wide and sqrt(3) a ny high (ny even).
  const int nx = 12, ny = 10;
  const double a = 0.37, w = 2 * a * nx, h = std::sqrt(3.0) * a * ny;
  std::vector<double> x, y, r;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      x.push_back(2 * a * i + a * (j % 2));
      y.push_back(std::sqrt(3.0) * a * j);
      r.push_back(a);
    }
  EXPECT_NEAR(free_area_fraction(r, w * h), 1.0 - std::numbers::pi / (2 * std::sqrt(3.0)), 1e-12);

  std::vector<ContactPair> contacts;
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = i + 1; k < n; ++k) {
      double dx = x[k] - x[i], dy = y[k] - y[i];
      dx -= w * std::nearbyint(dx / w), dy -= h * std::nearbyint(dy / h);
      if (std::abs(std::hypot(dx, dy) - 2 * a) < 1e-9)
        contacts.push_back({static_cast<std::int64_t>(i), static_cast<std::int64_t>(k)});
    }
  EXPECT_EQ(contacts.size(), 3 * n);
  EXPECT_NEAR(mean_coordination(n, contacts), 6.0, 1e-12);
  for (int z : coordination_numbers(n, contacts)) EXPECT_EQ(z, 6);
}

TEST(AnalysisFreeArea, DuplicatesCountOnceAndBadInputThrows) {
  const std::vector<ContactPair> c{{0, 1}, {1, 0}, {1, 2}};
  EXPECT_EQ(coordination_numbers(3, c), (std::vector<int>{1, 2, 1}));
  EXPECT_NEAR(mean_coordination(3, c), 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(free_area_fraction(std::vector<double>{1.0}, 4.0), 1.0 - std::numbers::pi / 4, 1e-15);
  EXPECT_THROW(free_area_fraction(std::vector<double>{1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(free_area_fraction(std::vector<double>{-1.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(coordination_numbers(2, std::vector<ContactPair>{{0, 2}}), std::invalid_argument);
  EXPECT_THROW(coordination_numbers(2, std::vector<ContactPair>{{1, 1}}), std::invalid_argument);
  EXPECT_THROW(mean_coordination(0, {}), std::invalid_argument);
}

}  // namespace
}  // namespace crumble
