#include "analysis/tessellation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "support/lattices.hpp"

namespace crumble {
namespace {

Tessellation of(const test::Lattice& l) { return radical_tessellation(l.x, l.y, l.r, l.xlo, l.xhi, l.ylo, l.yhi); }

double total_area(const Tessellation& t) {
  double s = 0;
  for (const double a : t.area) s += a;
  return s;
}

TEST(AnalysisTessellation, HexagonalCellsAreRegularHexagons) {
  const double p = 0.01;
  const auto l = test::hexagonal(12, 6, p, 0.5 * p, 0.3 * p);
  const Tessellation t = of(l);
  ASSERT_EQ(t.size(), 72u);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const int row = static_cast<int>(i) / 12;
    EXPECT_EQ(t.edge[i], row == 0 || row == 5 ? 1 : 0) << i;
    if (t.edge[i]) continue;
    EXPECT_NEAR(t.area[i], std::sqrt(3.0) / 2 * p * p, 1e-12 * p * p) << i;  // the closed-form cell
    ASSERT_EQ(t.faces_of(i).size(), 6u) << i;
    for (const CellFace& f : t.faces_of(i)) EXPECT_NEAR(f.length, p / std::sqrt(3.0), 1e-12 * p);
  }
  EXPECT_NEAR(total_area(t), (l.xhi - l.xlo) * (l.yhi - l.ylo), 1e-12 * p * p);
}

TEST(AnalysisTessellation, SquareCellsAreSquares) {
  const double p = 2.0;
  const auto l = test::square(8, 5, p, 0.4 * p);
  const Tessellation t = of(l);
  for (std::size_t i = 8; i < 32; ++i) {
    EXPECT_EQ(t.edge[i], 0);
    EXPECT_NEAR(t.area[i], p * p, 1e-10) << i;
  }
  EXPECT_NEAR(total_area(t), 8 * p * (l.yhi - l.ylo), 1e-10);
}

TEST(AnalysisTessellation, RadicalLineBetweenUnequalDiscs) {
  // Two discs d = W / 2 apart in a strip of width W: each cell is a band bounded by the
  // radical lines to the other disc and to its image, at x = (d^2 + a1^2 - a2^2) / (2 d)
  // from disc 1 on both sides, so cell 1 is (d^2 + a1^2 - a2^2) / d wide.
  const double W = 4.0, d = 2.0, a1 = 0.9, a2 = 0.5, H = 1.0;
  const std::vector<double> x = {1.0, 3.0}, y = {0.5, 0.5}, r = {a1, a2};
  const Tessellation t = radical_tessellation(x, y, r, 0.0, W, 0.0, H);
  EXPECT_NEAR(t.area[0], H * (d * d + a1 * a1 - a2 * a2) / d, 1e-12);
  EXPECT_NEAR(t.area[1], H * (d * d + a2 * a2 - a1 * a1) / d, 1e-12);
  EXPECT_EQ(t.edge[0], 1);
  EXPECT_EQ(t.edge[1], 1);
  ASSERT_EQ(t.faces_of(0).size(), 2u);  // the other disc, directly and through x = W
  for (const CellFace& f : t.faces_of(0)) {
    EXPECT_EQ(f.neighbour, 1u);
    EXPECT_NEAR(std::fabs(f.nx), 1.0, 1e-12);
    EXPECT_NEAR(f.length, H, 1e-12);
  }
}

TEST(AnalysisTessellation, RandomDiscsTileTheStripSymmetrically) {
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  test::Lattice l;
  for (int i = 0; i < 400; ++i) l.add(10 * u(rng), 5 * u(rng), 0.05 + 0.2 * u(rng));
  l.xlo = 0, l.xhi = 10;
  l.bound();
  const Tessellation t = of(l);
  EXPECT_NEAR(total_area(t), 10 * (l.yhi - l.ylo), 1e-9);
  // Each face is seen from both sides: same length, opposite normal.
  for (std::size_t i = 0; i < t.size(); ++i)
    for (const CellFace& f : t.faces_of(i)) {
      bool found = false;
      for (const CellFace& g : t.faces_of(f.neighbour))
        found = found || (g.neighbour == i && std::fabs(g.length - f.length) < 1e-9 && std::fabs(g.nx + f.nx) < 1e-9 &&
                          std::fabs(g.ny + f.ny) < 1e-9);
      EXPECT_TRUE(found) << i << " -> " << f.neighbour;
    }
}

TEST(AnalysisTessellation, PeriodicWrapChangesNoCell) {
  // The same packing shifted by 0.37 of the width, given partly beyond xhi and below xlo.
  const auto l = test::hexagonal(10, 6, 1.0, 0.45);
  auto shifted = l;
  for (std::size_t i = 0; i < l.x.size(); ++i) shifted.x[i] += (i % 2 ? 3.7 : 3.7 - 20.0);
  const Tessellation a = of(l), b = of(shifted);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a.area[i], b.area[i], 1e-12) << i;
    EXPECT_EQ(a.edge[i], b.edge[i]) << i;
  }
}

TEST(AnalysisTessellation, RejectsBadInput) {
  const std::vector<double> x = {0.5}, y = {0.5}, r = {0.1}, far = {2.0}, neg = {-0.1};
  EXPECT_THROW(radical_tessellation({}, {}, {}, 0, 1, 0, 1), std::invalid_argument);
  EXPECT_THROW(radical_tessellation(x, far, r, 0, 1, 0, 1), std::invalid_argument);
  EXPECT_THROW(radical_tessellation(x, y, neg, 0, 1, 0, 1), std::invalid_argument);
  EXPECT_THROW(radical_tessellation(x, y, r, 1, 1, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace crumble
