#include "analysis/bond_order.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support/lattices.hpp"

namespace crumble {
namespace {

using cplx = std::complex<double>;

Tessellation of(const test::Lattice& l) { return radical_tessellation(l.x, l.y, l.r, l.xlo, l.xhi, l.ylo, l.yhi); }

// Powders at least `margin` inside the strip's y bounds and off the edge.
std::vector<std::uint8_t> inner(const test::Lattice& l, const Tessellation& t, double margin) {
  std::vector<std::uint8_t> in(l.x.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    in[i] = !t.edge[i] && l.y[i] > l.ylo + margin && l.y[i] < l.yhi - margin ? 1 : 0;
  return in;
}

TEST(AnalysisBondOrder, PerfectHexagonalLatticeHasPsi6One) {
  const auto l = test::hexagonal(14, 10, 1.0, 0.5);
  const Tessellation t = of(l);
  const auto psi = bond_order(t, 6);
  std::size_t n = 0;
  for (std::size_t i = 0; i < psi.size(); ++i)
    if (!t.edge[i]) {
      EXPECT_NEAR(std::abs(psi[i] - cplx(1.0, 0.0)), 0.0, 1e-12) << i;
      ++n;
    }
  EXPECT_EQ(n, 14u * 8u);
  OrderOptions o;
  o.range = 4.0;
  std::vector<std::uint8_t> in(t.size());
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = t.edge[i] ? 0 : 1;
  const OrderResult r = order_statistics(l.x, l.y, psi, in, l.xlo, l.xhi, o);
  EXPECT_EQ(r.powders, 14u * 8u);
  EXPECT_NEAR(r.global, 1.0, 1e-12);
  EXPECT_NEAR(r.local, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.crystalline_fraction, 1.0);
  for (std::size_t k = 0; k < r.correlation.g.size(); ++k) EXPECT_NEAR(r.correlation.g[k], 1.0, 1e-12) << k;
  EXPECT_TRUE(std::isinf(r.decay_length));  // no decay: order over the whole range
}

TEST(AnalysisBondOrder, SquareLatticeHasPsi6ZeroAndPsi4One) {
  const auto l = test::square(10, 8, 1.0, 0.5);
  const Tessellation t = of(l);
  const auto psi6 = bond_order(t, 6), psi4 = bond_order(t, 4);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t.edge[i]) continue;
    EXPECT_NEAR(std::abs(psi6[i]), 0.0, 1e-9) << i;
    EXPECT_NEAR(std::abs(psi4[i] - cplx(1.0, 0.0)), 0.0, 1e-9) << i;
  }
}

TEST(AnalysisBondOrder, TurnedLatticeHasThePhaseOfItsTurn) {
  // Turned by -beta, every bond turns with it: psi_6 = exp(-6 i beta).
  double beta = 0;
  const auto l = test::turned_hexagonal(3, 1.0, 0.5, 9.0, &beta);
  const Tessellation t = of(l);
  const auto psi = bond_order(t, 6);
  const auto in = inner(l, t, 2.0);
  std::size_t n = 0;
  for (std::size_t i = 0; i < psi.size(); ++i)
    if (in[i]) {
      EXPECT_NEAR(std::abs(psi[i] - std::polar(1.0, -6.0 * beta)), 0.0, 1e-9) << i;
      EXPECT_NEAR(t.area[i], std::sqrt(3.0) / 2, 1e-9) << i;
      ++n;
    }
  EXPECT_GT(n, 50u);
}

TEST(AnalysisBondOrder, TwoGrainsTurnedByThirtyDegrees) {
  // A rotation field of two values: below, rows along x (psi_6 = 1); above, a gap of one
  // pitch on, the lattice turned by 90 degrees (30 modulo 60: psi_6 = -1), its pitch
  // p' = 26 / (15 sqrt 3) so that 15 periods sqrt(3) p' fit the width 26.
  auto l = test::hexagonal(26, 10, 1.0, 0.45);
  const double top = l.y.back(), q = 26.0 / (15.0 * std::sqrt(3.0));
  const std::size_t lower = l.x.size();
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 9; ++j) l.add(std::sqrt(3.0) / 2 * q * i, top + 1.0 + q * (j + 0.5 * (i % 2)), 0.45);
  l.bound();
  const Tessellation t = of(l);
  const auto psi = bond_order(t, 6);
  const double cut = top + 0.5;  // the interface
  std::size_t n_lo = 0, n_hi = 0, n = 0;
  std::vector<std::uint8_t> in(t.size());
  for (std::size_t i = 0; i < psi.size(); ++i) {
    in[i] = t.edge[i] ? 0 : 1;
    n += in[i];
    if (!in[i] || std::fabs(l.y[i] - cut) < 2.5) continue;  // grain interiors only
    const cplx want = i < lower ? cplx(1.0, 0.0) : cplx(-1.0, 0.0);
    EXPECT_NEAR(std::abs(psi[i] - want), 0.0, 1e-9) << i;
    (i < lower ? n_lo : n_hi) += 1;
  }
  ASSERT_GT(n_lo, 100u);
  ASSERT_GT(n_hi, 100u);
  // Globally the two grains cancel, up to the powders near the interface.
  OrderOptions o;
  o.range = 3.0;
  const OrderResult r = order_statistics(l.x, l.y, psi, in, l.xlo, l.xhi, o);
  const double rest = static_cast<double>(n - n_lo - n_hi);
  EXPECT_NEAR(r.global, std::fabs(static_cast<double>(n_lo) - static_cast<double>(n_hi)) / n, rest / n);
  EXPECT_GT(r.local, static_cast<double>(n_lo + n_hi) / n);
  EXPECT_LT(r.global, 0.25);
}

TEST(AnalysisBondOrder, CorrelationOfAPhaseWaveAcrossThePeriodicBoundary) {
  // One row of 40 powders, psi = exp(i k x) with k = 2 pi 3 / W: pairs n pitches apart
  // (the nearest image, across x = W too) give g_6(n) = cos(k n).
  const int m = 40;
  std::vector<double> x, y(m, 0.0);
  std::vector<cplx> psi;
  const double k = 2 * std::numbers::pi * 3 / m;
  for (int i = 0; i < m; ++i) x.push_back(i + 0.25), psi.push_back(std::polar(1.0, k * (i + 0.25)));
  const std::vector<std::uint8_t> in(m, 1);
  const BondCorrelation c = bond_correlation(x, y, psi, in, 0.0, m, 1.0, 12.0);
  ASSERT_EQ(c.g.size(), 12u);
  for (std::size_t b = 0; b < 12; ++b) {
    EXPECT_DOUBLE_EQ(c.r[b], b + 1.0);
    EXPECT_EQ(c.pairs[b], static_cast<std::size_t>(m)) << b;  // every powder, one partner each way
    EXPECT_NEAR(c.g[b], std::cos(k * (b + 1.0)), 1e-12) << b;
  }
  EXPECT_THROW(bond_correlation(x, y, psi, in, 0.0, m, 1.0, 25.0), std::invalid_argument);
}

TEST(AnalysisBondOrder, DecayLengthOfAnExponential) {
  std::vector<double> r, g;
  for (int k = 1; k <= 20; ++k) r.push_back(k), g.push_back(0.8 * std::exp(-k / 3.7));
  EXPECT_NEAR(decay_length(r, g), 3.7, 1e-12);  // the bins below 0.05 (noise) are not fitted
  g.assign(20, 0.6);
  EXPECT_TRUE(std::isinf(decay_length(r, g)));
  g.assign(20, 0.01);
  EXPECT_TRUE(std::isnan(decay_length(r, g)));
}

}  // namespace
}  // namespace crumble
