// The initial grids (section 3): no two powders touch; the hexagonal grid's geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "protocol/sample.hpp"

using namespace crumble;

namespace {
double min_gap(const Sample& s) {
  const auto& p = s.p;
  double g = 1e300;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      double dx = p.x[b] - p.x[a];
      dx -= s.box.lx() * std::round(dx / s.box.lx());  // periodic in x
      const double dy = p.y[b] - p.y[a];
      g = std::min(g, std::sqrt(dx * dx + dy * dy) - p.radius[a] - p.radius[b]);
    }
  return g;
}
}  // namespace

TEST(Sample, SquareAndHexGridsHaveNoContacts) {
  for (bool hex : {false, true})
    for (double delta : {0.0, 3.0}) {
      SampleSpec s;
      s.nx = 12;
      s.ny = 10;
      s.delta = delta;
      s.hex = hex;
      s.jitter = 0.2;  // the largest the gap allows is used
      const Sample smp = make_sample(s);
      EXPECT_GT(min_gap(smp), 0.0) << "hex " << hex << " delta " << delta;
      for (std::size_t i = 0; i < smp.p.size(); ++i) {
        EXPECT_GT(smp.p.y[i] - smp.p.radius[i], smp.box.ylo);
        EXPECT_LT(smp.p.y[i] + smp.p.radius[i], smp.box.yhi);
      }
    }
}

TEST(Sample, HexGridGeometry) {
  SampleSpec s;
  s.nx = 8;
  s.ny = 6;
  s.hex = true;
  s.jitter = 0.0;
  const Sample smp = make_sample(s);
  const double p = smp.pitch;
  EXPECT_NEAR(p, 1.1 * 2e-4, 1e-15);
  // Row r, column c at ((c + 0.5 + (r % 2) / 2) p, p / 2 + r sqrt(3)/2 p): six neighbours at one pitch.
  const auto& q = smp.p;
  EXPECT_NEAR(q.x[8] - q.x[0], 0.5 * p, 1e-15);
  EXPECT_NEAR(q.y[8] - q.y[0], 0.5 * std::sqrt(3.0) * p, 1e-15);
  EXPECT_NEAR(std::hypot(q.x[8] - q.x[0], q.y[8] - q.y[0]), p, 1e-15);
  EXPECT_NEAR(smp.box.yhi, 5 * 0.5 * std::sqrt(3.0) * p + p, 1e-15);
  // Square grid: the same powders one pitch straight up.
  s.hex = false;
  const Sample sq = make_sample(s);
  EXPECT_NEAR(sq.p.x[8] - sq.p.x[0], 0.0, 1e-15);
  EXPECT_NEAR(sq.p.y[8] - sq.p.y[0], p, 1e-15);
}

TEST(Sample, RandomPlacementFillsTheHexGridsBoxWithoutContacts) {
  for (double delta : {0.0, 3.0}) {
    SampleSpec s;
    s.nx = 30;
    s.ny = 24;
    s.delta = delta;
    s.seed = 4;
    s.hex = true;
    const Sample grid = make_sample(s);
    s.random = true;
    const Sample rnd = make_sample(s);
    // The grid's count, box and radii (the same draws), so the same density.
    ASSERT_EQ(rnd.p.size(), grid.p.size());
    EXPECT_EQ(rnd.box.xlo, grid.box.xlo);
    EXPECT_EQ(rnd.box.xhi, grid.box.xhi);
    EXPECT_EQ(rnd.box.ylo, grid.box.ylo);
    EXPECT_EQ(rnd.box.yhi, grid.box.yhi);
    EXPECT_EQ(rnd.p.radius, grid.p.radius);
    // No two touch (at least the 1% gap of a_i + a_j) and every powder is inside the box.
    EXPECT_GT(min_gap(rnd), 0.0099 * 2 * (1e-4 * (1 - 0.03 * delta))) << delta;
    for (std::size_t i = 0; i < rnd.p.size(); ++i) {
      EXPECT_GT(rnd.p.y[i] - rnd.p.radius[i], rnd.box.ylo);
      EXPECT_LT(rnd.p.y[i] + rnd.p.radius[i], rnd.box.yhi);
      EXPECT_GE(rnd.p.x[i], rnd.box.xlo);
      EXPECT_LT(rnd.p.x[i], rnd.box.xhi);
    }
    // Not the grid: most powders lie far from every grid site.
    std::size_t off = 0;
    for (std::size_t i = 0; i < rnd.p.size(); ++i) {
      double best = 1e300;
      for (std::size_t k = 0; k < grid.p.size(); ++k)
        best = std::min(best, std::hypot(rnd.p.x[i] - grid.p.x[k], rnd.p.y[i] - grid.p.y[k]));
      off += best > 0.1 * grid.pitch ? 1 : 0;
    }
    EXPECT_GT(off, rnd.p.size() / 2) << delta;
    // The same seed gives the same sample, another seed another one.
    const Sample again = make_sample(s);
    EXPECT_EQ(again.p.x, rnd.p.x);
    EXPECT_EQ(again.p.y, rnd.p.y);
    s.seed = 5;
    const Sample other = make_sample(s);
    ASSERT_EQ(other.p.size(), rnd.p.size());
    EXPECT_NE(other.p.x, rnd.p.x);
  }
}

TEST(Sample, RandomPlacementRefusesABoxTooFull) {
  SampleSpec s;
  s.nx = 10;
  s.ny = 10;
  s.hex = s.random = true;
  s.spacing = 1.0;  // the touching grid: 0.91 of the box covered
  EXPECT_THROW(make_sample(s), std::invalid_argument);
}
