#include "analysis/box_count.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <cstdint>
#include <vector>

namespace crumble {
namespace {

const Domain unit{0, 1, 0, 1};

// Uniform random numbers in [0, 1) from a fixed seed (a small LCG: the same sets everywhere).
struct Rng {
  std::uint64_t s;
  double operator()() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

// Centres of the cells kept by a Sierpinski carpet of the given level in [0, 1]^2.
void carpet(int level, std::vector<double>& x, std::vector<double>& y) {
  int n = 1;
  for (int l = 0; l < level; ++l) n *= 3;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      bool hole = false;
      for (int a = i, b = j; a > 0 || b > 0; a /= 3, b /= 3)
        if (a % 3 == 1 && b % 3 == 1) hole = true;
      if (hole) continue;
      x.push_back((i + 0.5) / n);
      y.push_back((j + 0.5) / n);
    }
}

TEST(AnalysisBoxCount, DenseStraightLineHasDimensionOne) {
  std::vector<double> x, y;
  for (int i = 0; i < 20000; ++i) {
    x.push_back(i / 19999.0);
    y.push_back(0.2 + 0.6 * x.back());
  }
  BoxCountOptions o;
  o.min_size = 1.0 / 200;
  const auto r = box_count(x, y, {}, unit, o);
  EXPECT_NEAR(r.fractal_dimension, 1.0, 0.05);
  EXPECT_GT(r.r2, 0.99);
}

TEST(AnalysisBoxCount, FilledSquareHasDimensionTwo) {
  std::vector<double> x, y;
  for (int i = 0; i < 400; ++i)
    for (int j = 0; j < 400; ++j) x.push_back((i + 0.5) / 400), y.push_back((j + 0.5) / 400);
  BoxCountOptions o;
  o.min_size = 1.0 / 100;
  const auto r = box_count(x, y, {}, unit, o);
  EXPECT_NEAR(r.fractal_dimension, 2.0, 0.05);
  EXPECT_GT(r.r2, 0.999);
  // Every box holds a point: N = n^2 exactly.
  for (std::size_t i = 0; i < r.sizes.size(); ++i)
    EXPECT_EQ(r.counts[i], static_cast<std::size_t>(r.columns[i]) * r.columns[i]);
}

TEST(AnalysisBoxCount, SierpinskiCarpetHasDimensionLog8OverLog3) {
  std::vector<double> x, y;
  carpet(5, x, y);
  ASSERT_EQ(x.size(), 32768u);  // 8^5
  const auto r = box_count(x, y, {}, unit);  // default min size: the cell spacing 1/243
  EXPECT_NEAR(r.min_size, 1.0 / 243, 1e-12);
  EXPECT_NEAR(r.fractal_dimension, std::log(8.0) / std::log(3.0), 0.05);
  EXPECT_GT(r.r2, 0.99);
}

TEST(AnalysisBoxCount, BoxesTileTheDomainAndFitWindowStopsAtHalfTheDomain) {
  std::vector<double> x, y;
  carpet(4, x, y);
  const Domain d{0, 2, 0, 1.5};
  for (auto& v : x) v *= 2;
  for (auto& v : y) v *= 1.5;
  const auto r = box_count(x, y, {}, d);
  ASSERT_GE(r.sizes.size(), 4u);
  for (std::size_t i = 0; i < r.sizes.size(); ++i) {
    EXPECT_EQ(r.rows[i], std::max(1, static_cast<int>(std::nearbyint(0.75 * r.columns[i]))));
    EXPECT_NEAR(r.sizes[i] * r.sizes[i] * r.columns[i] * r.rows[i], 3.0, 1e-12);  // n m s^2 = area
    if (i > 0) {
      EXPECT_GT(r.sizes[i], r.sizes[i - 1]);
    }
  }
  EXPECT_EQ(r.columns.back(), 1);  // the largest box is the sample width
  // The window starts at the first size whose boxes hold 8 centres on average.
  const double n = static_cast<double>(x.size());
  EXPECT_GE(n, 8.0 * r.centre_counts[r.fit_first]);
  if (r.fit_first > 0) {
    EXPECT_LT(n, 8.0 * r.centre_counts[r.fit_first - 1]);
  }
  EXPECT_LE(r.sizes[r.fit_last], 0.5 * 1.5 + 1e-12);
  ASSERT_LT(r.fit_last + 1, r.sizes.size());
  EXPECT_GT(r.sizes[r.fit_last + 1], 0.5 * 1.5);
}

// A straight crack of discs crossing x = 1 in a periodic unit box counts the same
// boxes as the same crack shifted by half the width to the middle (power-of-two
// column counts keep the shift a whole number of boxes for every size).
TEST(AnalysisBoxCount, PeriodicWrapDoesNotSplitACrack) {
  std::vector<double> xa, xb, y, r;
  for (int i = 0; i < 120; ++i) {
    const double t = i / 119.0;
    const double x = 0.7 + 0.6 * t;  // 0.7 .. 1.3
    xa.push_back(x >= 1 ? x - 1 : x);
    xb.push_back(x - 0.5);  // 0.2 .. 0.8
    y.push_back(0.3 + 0.25 * t);
    r.push_back(0.004);
  }
  BoxCountOptions o;
  o.periodic_x = true;
  o.columns = {1, 2, 4, 8, 16, 32, 64, 128};
  o.min_occupancy = 0;  // every size below half the set's extent: the wrap alone is tested
  const auto a = box_count(xa, y, r, unit, o);
  const auto b = box_count(xb, y, r, unit, o);
  ASSERT_EQ(a.counts.size(), 8u);
  EXPECT_EQ(a.counts, b.counts);
  EXPECT_DOUBLE_EQ(a.fractal_dimension, b.fractal_dimension);
  EXPECT_NEAR(a.fractal_dimension, 1.0, 0.05);
  // Unwrapped x beyond the boundary gives the same as the wrapped values.
  std::vector<double> xu;
  for (int i = 0; i < 120; ++i) xu.push_back(0.7 + 0.6 * i / 119.0);
  EXPECT_EQ(box_count(xu, y, r, unit, o).counts, a.counts);
}

TEST(AnalysisBoxCount, DiscAtTheBoundaryWrapsOnlyWhenPeriodic) {
  const std::vector<double> x{0.999}, y{0.5}, r{0.05};
  // Ten columns of 0.1: the disc reaches column 9 and, wrapped, column 0; rows 4 and 5.
  EXPECT_EQ(count_boxes(x, y, r, unit, true, 10), 4u);
  EXPECT_EQ(count_boxes(x, y, r, unit, false, 10), 2u);
  // A point counts its own box only.
  EXPECT_EQ(count_boxes(x, y, {}, unit, true, 10), 1u);
}

TEST(AnalysisBoxCount, DiscOverlapIsExactAtTheCorners) {
  // Disc at the centre of box (5, 5) of a 10 x 10 grid: the edge neighbours are 0.05
  // away, the diagonal ones 0.05 sqrt 2 = 0.0707, the next ring 0.15.
  const std::vector<double> x{0.55}, y{0.55};
  EXPECT_EQ(count_boxes(x, y, std::vector<double>{0.12}, unit, false, 10), 9u);
  EXPECT_EQ(count_boxes(x, y, std::vector<double>{0.06}, unit, false, 10), 5u);
  EXPECT_EQ(count_boxes(x, y, std::vector<double>{0.04}, unit, false, 10), 1u);
}

TEST(AnalysisBoxCount, BadInputThrows) {
  const std::vector<double> none;
  EXPECT_THROW(box_count(none, none, {}, unit), std::invalid_argument);
  const std::vector<double> x{0.5, 1.5}, y{0.5, 0.5};
  EXPECT_THROW(box_count(x, y, {}, unit), std::invalid_argument);  // x outside, not periodic
  const std::vector<double> y_out{0.5, 1.2};
  BoxCountOptions per;
  per.periodic_x = true;
  EXPECT_THROW(box_count(x, y_out, {}, unit, per), std::invalid_argument);  // y never wraps
  EXPECT_THROW(box_count(x, y, std::vector<double>{0.1}, unit), std::invalid_argument);  // radius length
  EXPECT_THROW(box_count(x, y, {}, Domain{1, 0, 0, 1}), std::invalid_argument);
  BoxCountOptions big;
  big.min_size = 2.0;  // only one size: no fit window
  EXPECT_THROW(box_count(std::vector<double>{0.5}, std::vector<double>{0.5}, {}, unit, big), std::invalid_argument);
}

TEST(AnalysisBoxCount, FortyThousandTouchingDiscsFillTheDomain) {
  // (Its speed: BM_BoxCount in bench/bench_kernel.cpp.)
  // 200 x 200 hexagonal lattice of touching discs, radius 0.5, filling the box.
  std::vector<double> x, y, r;
  const double h = std::sqrt(3.0) / 2;
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i) {
      x.push_back(i + 0.5 * (j % 2) + 0.25);
      y.push_back(0.5 + j * h);
      r.push_back(0.5);
    }
  const Domain d{0, 200, 0, 0.5 + 199 * h + 0.5};
  BoxCountOptions o;
  o.periodic_x = true;
  const auto res = box_count(x, y, r, d, o);
  EXPECT_NEAR(res.min_size, 1.0, 1e-12);  // mean diameter
  EXPECT_NEAR(res.fractal_dimension, 2.0, 0.02);
  // The centres alone: default min size = the nearest-neighbour distance 1.
  const auto pts = box_count(x, y, {}, d, o);
  EXPECT_NEAR(pts.min_size, 1.0, 1e-9);
  EXPECT_NEAR(pts.fractal_dimension, 2.0, 0.02);
}


// Known dimensions at several point densities, with the window chosen from the data.
TEST(AnalysisBoxCount, RandomPointsOnALineAtSeveralDensities) {
  for (int n : {300, 3000, 30000}) {
    Rng u{7};
    std::vector<double> x, y;
    for (int i = 0; i < n; ++i) {
      const double t = u();
      x.push_back(0.05 + 0.9 * t);
      y.push_back(0.1 + 0.7 * t);
    }
    const auto r = box_count(x, y, {}, unit);
    EXPECT_FALSE(r.window_relaxed) << n;
    EXPECT_NEAR(r.fractal_dimension, 1.0, 0.06) << n << " points";
    EXPECT_GE(r.sizes[r.fit_last] / r.sizes[r.fit_first], 8.0) << n;  // at least 0.9 decades
  }
}

TEST(AnalysisBoxCount, RandomPointsOnACircleAtSeveralDensities) {
  for (int n : {500, 5000, 50000}) {
    Rng u{11};
    std::vector<double> x, y;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * u();
      x.push_back(0.5 + 0.4 * std::cos(a));
      y.push_back(0.5 + 0.4 * std::sin(a));
    }
    EXPECT_NEAR(box_count(x, y, {}, unit).fractal_dimension, 1.0, 0.06) << n << " points";
  }
}

TEST(AnalysisBoxCount, RandomPointsFillingASquareAtSeveralDensities) {
  for (int n : {1000, 10000, 100000}) {
    Rng u{3};
    std::vector<double> x, y;
    for (int i = 0; i < n; ++i) x.push_back(u()), y.push_back(u());
    EXPECT_NEAR(box_count(x, y, {}, unit).fractal_dimension, 2.0, 0.1) << n << " points";
  }
}

TEST(AnalysisBoxCount, SierpinskiTriangleByChaosGameAtSeveralDensities) {
  const double vx[3] = {0.0, 1.0, 0.5}, vy[3] = {0.0, 0.0, 0.8660254037844386};
  for (int n : {3000, 30000, 300000}) {
    Rng u{5};
    std::vector<double> x, y;
    double px = 0.3, py = 0.3;
    for (int i = 0; i < n + 50; ++i) {
      const int k = std::min(2, static_cast<int>(3 * u()));
      px = 0.5 * (px + vx[k]), py = 0.5 * (py + vy[k]);
      if (i >= 50) x.push_back(px), y.push_back(py);
    }
    EXPECT_NEAR(box_count(x, y, {}, unit).fractal_dimension, std::log(3.0) / std::log(2.0), 0.08) << n << " points";
  }
}

TEST(AnalysisBoxCount, RandomLineAcrossThePeriodicBoundary) {
  // A horizontal-ish line crossing x = 1 wrapped into the box; periodic counting sees one line.
  Rng u{9};
  std::vector<double> x, y;
  for (int i = 0; i < 5000; ++i) {
    const double t = u();
    x.push_back(std::fmod(0.6 + t, 1.0));
    y.push_back(0.2 + 0.3 * t);
  }
  BoxCountOptions o;
  o.periodic_x = true;
  EXPECT_NEAR(box_count(x, y, {}, unit, o).fractal_dimension, 1.0, 0.06);
}

TEST(AnalysisBoxCount, CracksOfTouchingDiscs) {
  // A straight chain of touching discs across a periodic sample 200 diameters wide: the
  // occupancy cut keeps boxes several discs wide, where the chain's thickness adds
  // little; a sample filled with touching discs counts as a filled region.
  const double d = 1.0 / 200, a = 0.5 * d;
  std::vector<double> x, y, r;
  for (int i = 0; i < 200; ++i) x.push_back((i + 0.5) * d), y.push_back(0.37), r.push_back(a);
  BoxCountOptions o;
  o.periodic_x = true;
  const auto line = box_count(x, y, r, unit, o);
  EXPECT_GT(line.fractal_dimension, 0.97);
  EXPECT_LT(line.fractal_dimension, 1.15);
  EXPECT_GE(line.sizes[line.fit_first], 8 * d * (1 - 1e-9));
  x.clear(), y.clear(), r.clear();
  for (int j = 0; j < 230; ++j)
    for (int i = 0; i < 200; ++i) {
      const double yy = (j + 0.5) * d * 0.8660254037844386;
      if (yy > 1 - a) continue;
      x.push_back((i + 0.5 + 0.5 * (j % 2)) * d), y.push_back(yy), r.push_back(a);
    }
  EXPECT_NEAR(box_count(x, y, r, unit, o).fractal_dimension, 2.0, 0.05);
}

}  // namespace
}  // namespace crumble
