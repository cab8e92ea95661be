// The initial grids (section 3): no two powders touch; the hexagonal grid's geometry.
#include <gtest/gtest.h>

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
