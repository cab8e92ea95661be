#include "analysis/rigidity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../support/lattices.hpp"
#include "analysis/close_pairs.hpp"
#include "analysis/packing_measures.hpp"

namespace crumble {
namespace {

using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// A hexagonal crystal of pitch 1, 12 per row, 8 rows, periodic in x, the discs
// overlapping by 1e-9 of a diameter: every neighbour pair is a contact.
test::Lattice crystal() { return test::hexagonal(12, 8, 1.0, 0.5 * (1 + 1e-9)); }

TEST(AnalysisRigidity, AHexagonalCrystalHasSixContactsAndNoRattlers) {
  const auto l = crystal();
  // Rows 0 and 7 are the layers; the free powders' cells are inside the strip.
  std::vector<std::uint8_t> group(l.x.size(), 0);
  for (std::size_t i = 0; i < l.x.size(); ++i) group[i] = i < 12 ? 1 : i >= 84 ? 2 : 0;
  const Packing p{l.x, l.y, l.r, group, {}, l.xlo, l.xhi};
  const PackingReport r = measure_packing(p, PackingOptions{});
  EXPECT_DOUBLE_EQ(r.value("isostatic_coordination"), 3.0);  // frictional by default
  EXPECT_DOUBLE_EQ(r.value("free_coordination"), 6.0);
  EXPECT_DOUBLE_EQ(r.value("backbone_coordination"), 6.0);
  EXPECT_DOUBLE_EQ(r.value("coordination_excess"), 3.0);
  EXPECT_DOUBLE_EQ(r.value("rattler_fraction"), 0.0);
  ASSERT_NE(r.field("contacts"), nullptr);
  EXPECT_DOUBLE_EQ((*r.field("contacts"))[0], 4.0);  // a bottom-row powder: two beside, two above
  PackingOptions frictionless;
  frictionless.frictional = false;
  EXPECT_DOUBLE_EQ(measure_packing(p, frictionless).value("coordination_excess"), 2.0);  // 6 - 4
}

TEST(AnalysisRigidity, RemovedContactsMakeKnownRattlers) {
  const auto l = crystal();
  Pairs c = overlapping_pairs(l.x, l.y, l.r, l.xlo, l.xhi);
  ASSERT_EQ(c.size(), 12u * 3 * 8 - 12 * 2);  // three per powder, less the top row's two upward
  std::vector<std::uint8_t> in(l.x.size(), 0);
  for (std::size_t i = 12; i < 84; ++i) in[i] = 1;  // rows 1-6
  // Powder a (row 2) keeps one contact, b (row 5) none, e (row 3, far from a) keeps two.
  const std::uint32_t a = 2 * 12 + 2, b = 5 * 12 + 8, e = 3 * 12 + 9;
  auto has = [](const std::pair<std::uint32_t, std::uint32_t>& q, std::uint32_t k) {
    return q.first == k || q.second == k;
  };
  Pairs cut;
  int kept_a = 0, kept_e = 0, lost = 0;
  for (const auto& q : c) {
    if (has(q, a) && kept_a++ >= 1) {
      ++lost;
      continue;
    }
    if (has(q, e) && kept_e++ >= 2) {
      ++lost;
      continue;
    }
    if (has(q, b)) {
      ++lost;
      continue;
    }
    cut.push_back(q);
  }
  EXPECT_EQ(lost, 5 + 4 + 6);
  const CoordinationResult r = coordination_statistics(l.x.size(), cut, in, true, 2);
  EXPECT_EQ(r.powders, 72u);
  // a and b are rattlers (1 and 0 contacts); every removed contact cost two powders one
  // each (all of them free, rows 1-6, so 2 * 15 from the 72 * 6).
  EXPECT_DOUBLE_EQ(r.rattler_fraction, 2.0 / 72);
  EXPECT_DOUBLE_EQ(r.mean, (72.0 * 6 - 2 * 15) / 72);
  EXPECT_DOUBLE_EQ(r.backbone, (72.0 * 6 - 2 * 15 - 1) / 70);
  EXPECT_DOUBLE_EQ(r.excess, r.backbone - 3.0);
  // Fewer than three: e (two contacts) is one too; without friction z_iso = 4.
  const CoordinationResult r3 = coordination_statistics(l.x.size(), cut, in, false, 3);
  EXPECT_DOUBLE_EQ(r3.rattler_fraction, 3.0 / 72);
  EXPECT_DOUBLE_EQ(r3.isostatic, 4.0);
  EXPECT_DOUBLE_EQ(r3.backbone, (72.0 * 6 - 2 * 15 - 1 - 2) / 69);
  const std::vector<std::uint8_t> none(l.x.size(), 0);
  EXPECT_TRUE(std::isnan(coordination_statistics(l.x.size(), cut, none, true, 2).mean));
}

TEST(AnalysisRigidity, ALinearResponseGivesItsModulus) {
  // stress = 2 + 3e6 strain up to 0.002, then a softer 1e5 slope: the window 0.002 reads 3e6.
  std::vector<double> s, t;
  for (int k = 0; k <= 40; ++k) {
    const double g = 1e-4 * k;
    s.push_back(g);
    t.push_back(g <= 0.002 + 1e-12 ? 2 + 3e6 * g : 2 + 3e6 * 0.002 + 1e5 * (g - 0.002));
  }
  const ModulusFit f = initial_modulus(s, t, 0.002 + 1e-12);
  EXPECT_EQ(f.points, 21u);
  EXPECT_NEAR(f.modulus, 3e6, 1e-3);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  // Over the whole series the slope is between the two.
  const ModulusFit all = initial_modulus(s, t, 1.0);
  EXPECT_LT(all.modulus, 3e6);
  EXPECT_GT(all.modulus, 1e5);
  // A leg out and back (the relaxation): only the rising stretch counts.
  std::vector<double> s2 = {0, 1e-3, 2e-3, 3e-3, 2e-3, 1e-3}, t2 = {0, 5, 10, 15, 0, -20};
  const ModulusFit leg = initial_modulus(s2, t2, 1.0);
  EXPECT_EQ(leg.points, 4u);
  EXPECT_NEAR(leg.modulus, 5000.0, 1e-9);
  // Two points are no fit.
  EXPECT_TRUE(std::isnan(initial_modulus(s, t, 1.5e-4).modulus));
}

TEST(AnalysisRigidity, LiveSlopeSumsGiveTheLeastSquaresSlope) {
  // Points added one at a time: stress = 7 + 2.5e5 strain plus an alternating +-0.3 (the
  // step-to-step oscillation), which averages out of the slope over many steps.
  SlopeSums s;
  std::vector<double> g, t;
  for (int k = 1; k <= 1000; ++k) {
    const double x = 5e-6 * k, y = 7 + 2.5e5 * x + (k % 2 ? 0.3 : -0.3);
    s.add(x, y), g.push_back(x), t.push_back(y);
  }
  EXPECT_NEAR(s.slope(), initial_modulus(g, t, 1.0).modulus, 1e-6);  // the same fit as the series'
  EXPECT_NEAR(s.slope(), 2.5e5, 0.01 * 2.5e5);
  SlopeSums two;
  two.add(0, 0), two.add(1, 1);
  EXPECT_TRUE(std::isnan(two.slope()));
}

TEST(AnalysisClosePairs, FindsThePairsABruteForceFinds) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-1.0, 11.0), uy(0.0, 6.0);  // x beyond the box: wrapped
  std::vector<double> x(400), y(400);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = ux(rng), y[i] = uy(rng);
  const double reach = 0.7;
  Pairs brute;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      double dx = x[j] - x[i];
      dx -= 10.0 * std::nearbyint(dx / 10.0);
      if (dx * dx + (y[j] - y[i]) * (y[j] - y[i]) < reach * reach) brute.emplace_back(i, j);
    }
  EXPECT_GT(brute.size(), 100u);
  EXPECT_EQ(close_pairs(x, y, 0.0, 10.0, reach), brute);
  EXPECT_THROW(close_pairs(x, y, 0.0, 10.0, 6.0), std::invalid_argument);  // beyond half the width
}

}  // namespace
}  // namespace crumble
