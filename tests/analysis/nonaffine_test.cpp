#include "analysis/nonaffine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../support/lattices.hpp"

namespace crumble {
namespace {

// A hexagonal crystal of pitch 1 (discs of diameter 1: lengths are in mean diameters),
// 20 per row, 12 rows, periodic in x, every powder measured.
struct Crystal {
  test::Lattice l = test::hexagonal(20, 12, 1.0, 0.5);
  std::vector<double> x1, y1;
  std::vector<std::uint8_t> all = std::vector<std::uint8_t>(l.x.size(), 1);
  double lx1 = 20.0;
  // x1 = F x0 (x wrapped into [0, F_xx 20)).
  void map(double fxx, double fxy, double fyx, double fyy) {
    lx1 = 20.0 * fxx;
    x1.resize(l.x.size()), y1.resize(l.x.size());
    for (std::size_t i = 0; i < l.x.size(); ++i) {
      x1[i] = fxx * l.x[i] + fxy * l.y[i];
      x1[i] -= lx1 * std::floor(x1[i] / lx1);
      y1[i] = fyx * l.x[i] + fyy * l.y[i];
    }
  }
  MotionWindow window() const { return {l.x, l.y, x1, y1, l.r, all, 0.0, 20.0, lx1}; }
};

std::size_t at(int col, int row) { return static_cast<std::size_t>(row * 20 + col); }

TEST(AnalysisNonaffine, AnAffineDeformationIsNotNonaffine) {
  Crystal c;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (std::size_t i = 0; i < c.l.x.size(); ++i) c.l.x[i] += u(rng), c.l.y[i] += u(rng);  // a disordered reference
  // Simple shear, a vertical squeeze, and a wider box: every vector through the periodic
  // boundary maps with the box.
  c.map(1.05, 0.3, 0.0, 0.9);
  const NonaffineResult r = nonaffine_motion(c.window(), NonaffineOptions{});
  EXPECT_EQ(r.powders, c.l.x.size());
  for (const double d : r.d2min) EXPECT_LT(d, 1e-24);
  EXPECT_LT(r.mean, 1e-24);
  EXPECT_DOUBLE_EQ(r.rearranging, 0.0);
  // The displacement field: the width's change and a field linear in y are affine.
  EXPECT_LT(r.u_rms, 1e-12);
}

TEST(AnalysisNonaffine, AnAddedFieldGivesItsRmsInTheDisplacements) {
  // Simple shear with a squeeze, plus a random displacement of each powder: the
  // non-affine displacements are that field (less its mean and its part linear in y, four
  // numbers of 480), and the fitted gradients are the map's.
  Crystal c;
  c.map(1.0, 0.25, 0.0, 0.97);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> e(-0.02, 0.02);
  double s2 = 0;
  for (std::size_t i = 0; i < c.x1.size(); ++i) {
    const double ex = e(rng), ey = e(rng);
    c.x1[i] += ex, c.y1[i] += ey, s2 += ex * ex + ey * ey;
  }
  const NonaffineResult r = nonaffine_motion(c.window(), NonaffineOptions{});
  EXPECT_NEAR(r.u_rms, std::sqrt(s2 / 240.0), 0.01 * std::sqrt(s2 / 240.0));
  const NonaffineDisplacements u = nonaffine_displacements(c.window());
  EXPECT_NEAR(u.gx, 0.25, 2e-3);
  EXPECT_NEAR(u.gy, -0.03, 2e-3);
  // An uncorrelated field: C_u falls below zero within the first bins.
  EXPECT_LT(r.u_zero, 2.5);
}

TEST(AnalysisNonaffine, AWaveOfDisplacementsCrossesZeroWhereTheBesselFunctionDoes) {
  // u = (cos(2 pi y / lambda), 0) on a hexagonal crystal of 80 x 60: over pairs at distance r
  // in every direction C_u(r) = J0(2 pi r / lambda), whose first zero is at 2.4048 lambda / (2 pi).
  const test::Lattice l = test::hexagonal(80, 60, 1.0, 0.5);
  const double lambda = 20.0, k = 2.0 * std::acos(-1.0) / lambda;
  std::vector<double> x1 = l.x, y1 = l.y;
  for (std::size_t i = 0; i < l.x.size(); ++i) x1[i] += 0.01 * std::cos(k * l.y[i]);
  const std::vector<std::uint8_t> all(l.x.size(), 1);
  const NonaffineResult r = nonaffine_motion({l.x, l.y, x1, y1, l.r, all, 0.0, 80.0, 80.0}, NonaffineOptions{});
  EXPECT_NEAR(r.u_zero, 2.4048 / k, 0.4);
  EXPECT_GT(r.u_corr_length, 2.0);
}

TEST(AnalysisNonaffine, ADisplacedPowderOnAnAffineMapGivesItsKnownResidual) {
  for (const double cutoff : {1.5, 2.5}) {
    Crystal c;
    c.map(1.0, 0.2, 0.0, 0.95);
    // Powder k moved by u beyond the map: its neighbours' vectors are symmetric about it, so
    // its best map is still F and D2_min = N |u|^2 / (N d^2). A neighbour at distance r sees
    // one vector off by u: D2_min = |u|^2 (1 - 2 r^2 / S) / N, Y = sum d0 d0^T = (S / 2) I,
    // S = sum |d0|^2 over its N neighbours: 6 at 1 (cutoff 1.5, S = 6); 6 each at 1, sqrt 3
    // and 2 (cutoff 2.5, S = 6 + 18 + 24 = 48).
    const std::size_t k = at(10, 6);
    const double ux = 0.03, uy = -0.04, u2 = ux * ux + uy * uy;
    c.x1[k] += ux, c.y1[k] += uy;
    NonaffineOptions o;
    o.cutoff = cutoff;
    o.threshold = 0.001;
    const NonaffineResult r = nonaffine_motion(c.window(), o);
    const double n = cutoff < 2 ? 6 : 18, s = cutoff < 2 ? 6 : 48;
    EXPECT_NEAR(r.d2min[k], u2, 1e-14) << cutoff;
    EXPECT_NEAR(r.d2min[at(11, 6)], u2 * (1 - 2 / s) / n, 1e-14) << cutoff;  // at distance 1
    EXPECT_NEAR(r.d2min[at(9, 5)], u2 * (1 - 2 / s) / n, 1e-14) << cutoff;   // row 5 is shifted by +1/2
    if (cutoff > 2) {
      EXPECT_NEAR(r.d2min[at(10, 8)], u2 * (1 - 6 / s) / n, 1e-14);  // sqrt 3 above
      EXPECT_NEAR(r.d2min[at(12, 6)], u2 * (1 - 8 / s) / n, 1e-14);  // 2 along the row
    }
    EXPECT_LT(r.d2min[at(0, 6)], 1e-24);  // far away, through the periodic boundary
    const double total =
        u2 + (cutoff < 2 ? 6 * u2 * (1 - 2 / s) / n : 6 * u2 * ((1 - 2 / s) + (1 - 6 / s) + (1 - 8 / s)) / n);
    EXPECT_NEAR(r.mean, total / 240.0, 1e-15) << cutoff;
    EXPECT_NEAR(r.median, 0.0, 1e-20);
    EXPECT_DOUBLE_EQ(r.rearranging, 1.0 / 240.0);  // only k is above 0.001
  }
}

TEST(AnalysisNonaffine, TooFewOrCollinearNeighboursAreNotMeasured) {
  // Three powders on a line: each has two neighbours or fewer, and they are collinear.
  const std::vector<double> x = {1, 2, 3}, y = {0, 0, 0}, r = {0.5, 0.5, 0.5};
  const std::vector<std::uint8_t> in = {1, 1, 1};
  const NonaffineResult res = nonaffine_motion({x, y, x, y, r, in, 0.0, 10.0, 10.0}, NonaffineOptions{});
  EXPECT_EQ(res.powders, 0u);
  EXPECT_TRUE(std::isnan(res.mean));
  EXPECT_TRUE(std::isnan(res.d2min[1]));
  const std::vector<double> short_y = {0, 0};
  EXPECT_THROW(nonaffine_motion({x, short_y, x, y, r, in, 0.0, 10.0, 10.0}, NonaffineOptions{}), std::invalid_argument);
}

TEST(AnalysisNonaffine, ACorrelatedFieldOfKnownLengthGivesThatLength) {
  // Rows of points one apart along x, each carrying an AR(1) field v_k = rho v_{k-1} +
  // sqrt(1 - rho^2) e_k: C(r) = rho^r = exp(-r / xi), xi = -1 / ln rho. The rows are
  // 40 apart, beyond the range, so only pairs within a row count.
  const double xi = 4.0, rho = std::exp(-1.0 / xi);
  const int per_row = 100000, rows = 4;
  std::vector<double> x, y, v;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int j = 0; j < rows; ++j) {
    double f = g(rng);
    for (int i = 0; i < per_row; ++i) {
      f = rho * f + std::sqrt(1 - rho * rho) * g(rng);
      x.push_back(i), y.push_back(40.0 * j), v.push_back(f);
    }
  }
  const std::vector<std::uint8_t> in(x.size(), 1);
  // Bins of 1 up to 20: C falls to the fit's floor 0.05 at r = xi ln 20 = 12. With 4 10^5
  // points the estimate's relative error is about 1/sqrt(4 10^5 / (2 xi)) per bin.
  const double est = correlation_length(x, y, v, in, 0.0, per_row, 1.0, 20.0);
  EXPECT_NEAR(est, xi, 0.05 * xi);
  // An uncorrelated field decays within the first bin.
  std::vector<double> w(x.size());
  for (auto& e : w) e = g(rng);
  const double white = correlation_length(x, y, w, in, 0.0, per_row, 1.0, 20.0);
  EXPECT_TRUE(std::isnan(white) || white < 0.5);
  // No spread: no length.
  const std::vector<double> flat(x.size(), 2.0);
  EXPECT_TRUE(std::isnan(correlation_length(x, y, flat, in, 0.0, per_row, 1.0, 20.0)));
}

}  // namespace
}  // namespace crumble
