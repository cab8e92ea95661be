#include "analysis/local_free_area.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "analysis/free_area.hpp"
#include "support/lattices.hpp"

namespace crumble {
namespace {

Tessellation of(const test::Lattice& l) { return radical_tessellation(l.x, l.y, l.r, l.xlo, l.xhi, l.ylo, l.yhi); }

TEST(AnalysisLocalFreeArea, HexagonalCellOfTouchingDiscs) {
  // Cell sqrt(3)/2 p^2, disc pi p^2 / 4: s = 1 - pi / (2 sqrt 3) = 0.0931, eq. (4) of the crystal.
  const double p = 3e-4;
  const auto l = test::hexagonal(12, 8, p, 0.5 * p);
  const Tessellation t = of(l);
  const auto s = local_free_area(t, l.r);
  std::vector<std::uint8_t> in(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    in[i] = t.edge[i] ? 0 : 1;
    if (in[i]) {
      EXPECT_NEAR(s[i], 1 - std::numbers::pi / (2 * std::sqrt(3.0)), 1e-12) << i;
    }
  }
  LocalFreeAreaOptions o;
  const LocalFreeAreaStats a = local_free_area_stats(s, in, {}, o);
  EXPECT_EQ(a.powders, 12u * 6u);
  EXPECT_NEAR(a.mean, 0.0931, 1e-4);
  EXPECT_NEAR(a.sd, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.large_hole_fraction, 0.0);  // 0.0931 < 0.2
  EXPECT_TRUE(std::isnan(a.crack_mean));
  EXPECT_TRUE(std::isnan(a.crack_rank_correlation));
  o.large_hole = 0.09;
  EXPECT_DOUBLE_EQ(local_free_area_stats(s, in, {}, o).large_hole_fraction, 1.0);
}

TEST(AnalysisLocalFreeArea, SquareCell) {
  const auto l = test::square(10, 6, 2.0, 1.0);
  const auto s = local_free_area(of(l), l.r);
  for (std::size_t i = 10; i < 50; ++i) EXPECT_NEAR(s[i], 1 - std::numbers::pi / 4, 1e-12) << i;
}

TEST(AnalysisLocalFreeArea, CellsAddUpToEquationFour) {
  // sum_i (A_i - pi a_i^2) / V over all cells is S_f of the strip (eq. 4), overlaps and all.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  test::Lattice l;
  for (int i = 0; i < 300; ++i) l.add(6 * u(rng), 4 * u(rng), 0.08 + 0.1 * u(rng));
  l.xlo = 0, l.xhi = 6;
  l.bound();
  const Tessellation t = of(l);
  const auto s = local_free_area(t, l.r);
  double free = 0;  // an empty power cell (a disc dominated by its neighbours) adds - pi a_i^2
  std::size_t empty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    free += t.area[i] > 0 ? s[i] * t.area[i] : -std::numbers::pi * l.r[i] * l.r[i];
    empty += t.area[i] > 0 ? 0 : 1;
  }
  EXPECT_GT(empty, 0u);  // this packing has some
  EXPECT_LT(empty, 30u);
  const double V = 6 * (l.yhi - l.ylo);
  EXPECT_NEAR(free / V, free_area_fraction(l.r, V), 1e-12);
}

TEST(AnalysisLocalFreeArea, StatisticsAndRankCorrelation) {
  // s = 0.1, 0.2, 0.3, 0.4 (and an excluded 0.9), the two loosest cracked: Spearman's rho
  // of ranks 1..4 with flags 0, 0, 1, 1 is 2 / sqrt(5).
  const std::vector<double> s = {0.3, 0.1, 0.9, 0.4, 0.2};
  const std::vector<std::uint8_t> in = {1, 1, 0, 1, 1}, crack = {1, 0, 1, 1, 0};
  LocalFreeAreaOptions o;
  o.large_hole = 0.25;
  const LocalFreeAreaStats a = local_free_area_stats(s, in, crack, o);
  EXPECT_EQ(a.powders, 4u);
  EXPECT_EQ(a.crack_powders, 2u);
  EXPECT_NEAR(a.mean, 0.25, 1e-15);
  EXPECT_NEAR(a.sd, std::sqrt(0.05 / 3), 1e-15);
  EXPECT_DOUBLE_EQ(a.large_hole_fraction, 0.5);
  EXPECT_NEAR(a.crack_mean, 0.35, 1e-15);
  EXPECT_NEAR(a.crack_rank_correlation, 2 / std::sqrt(5.0), 1e-15);
  // Cracks where it is dense: -2 / sqrt(5); ties take mid-ranks (no order: 0).
  const std::vector<std::uint8_t> dense = {0, 1, 0, 0, 1};
  EXPECT_NEAR(local_free_area_stats(s, in, dense, o).crack_rank_correlation, -2 / std::sqrt(5.0), 1e-15);
  const std::vector<double> tied = {0.1, 0.1, 0.2, 0.2};
  const std::vector<std::uint8_t> all(4, 1), alt = {0, 1, 0, 1};
  EXPECT_NEAR(local_free_area_stats(tied, all, alt, o).crack_rank_correlation, 0.0, 1e-15);
}

}  // namespace
}  // namespace crumble
