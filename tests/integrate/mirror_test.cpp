// Symmetries of the engine. Reflection (Engine::mirror_y, boundary.mirror): a
// packing reflected in y evolves as the reflection of the packing (x, vx the same; y
// reflected; vy and spins reversed), with friction, adhesion and tangential history.
// Galilean: a uniform extra velocity changes no relative motion.
#include <gtest/gtest.h>

#include <cmath>

#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
// An adhesive, frictional n x n packing with random velocities (not yet initialised).
void adhesive_packing(Engine& e, int n, unsigned seed, bool periodic_y) {
  random_packing(e, n, n, 1e-4, 0.05, 0.2, seed, periodic_y, 2.0, 0.02);
  e.cp = paper_contact(2.0, 0.3, 0.3, 0.5);
  e.set.dt = 2e-9;
  e.set.skin = 2e-5;
}
}  // namespace

TEST(Mirror, AReflectedPackingEvolvesAsTheReflection) {
  Engine a;
  adhesive_packing(a, 10, 11, false);
  a.init();
  a.run(300);  // contacts with tangential history
  ASSERT_GT(a.touching, 30u);
  Engine b = a;
  const double lo = a.box.ylo, hi = a.box.yhi;
  b.mirror_y(lo, hi);
  b.rebuild();
  a.run(300);
  b.run(300);
  ASSERT_EQ(a.touching, b.touching);
  double worst = 0;
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    // b's powders are a's, in b's own order after its spatial sorts: match by id.
    std::size_t j = 0;
    while (b.p.id[j] != a.p.id[i]) ++j;
    worst = std::max({worst, std::fabs(a.p.x[i] - b.p.x[j]) / 1e-4, std::fabs(a.p.y[i] - (lo + hi - b.p.y[j])) / 1e-4,
                      std::fabs(a.p.vx[i] - b.p.vx[j]) / 0.2, std::fabs(a.p.vy[i] + b.p.vy[j]) / 0.2,
                      std::fabs(a.p.omega[i] + b.p.omega[j]) * 1e-4 / 0.2});
  }
  EXPECT_LT(worst, 1e-9);
  // Without reversing the springs, the reflection is not the same motion.
  Engine c = a, d = a;
  d.mirror_y(lo, hi);
  for (auto& ds : d.contacts_mut().ds) ds = -ds;  // undo the springs' sign change
  d.rebuild();
  c.run(300);
  d.run(300);
  double off = 0;
  for (std::size_t i = 0; i < c.p.size(); ++i) {
    std::size_t j = 0;
    while (d.p.id[j] != c.p.id[i]) ++j;
    off = std::max(off, std::fabs(c.p.vy[i] + d.p.vy[j]) / 0.2);
  }
  EXPECT_GT(off, 1e-6);
}

TEST(Galilean, AUniformVelocityChangesNothingRelative) {
  // Contact forces depend on relative motion only: the same packing with every powder
  // given a uniform extra velocity U evolves the same, shifted by U t (periodic box, so
  // no layer or wall sees the frame).
  Engine a;
  adhesive_packing(a, 10, 12, true);
  a.init();
  a.run(300);
  Engine b = a;
  const double ux = 2.0, uy = -0.5;  // a few skins in the run
  for (std::size_t i = 0; i < b.p.size(); ++i) {
    b.p.vx[i] += ux;
    b.p.vy[i] += uy;
  }
  const double t0 = a.time;
  a.run(6000);
  b.run(6000);
  const double t = a.time - t0, lx = a.box.lx(), ly = a.box.ly();
  ASSERT_GT(b.rebuilds, a.rebuilds);  // b moved across its skin more often
  double worst = 0;
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    std::size_t j = 0;
    while (b.p.id[j] != a.p.id[i]) ++j;
    double dx = b.p.x[j] - ux * t - a.p.x[i], dy = b.p.y[j] - uy * t - a.p.y[i];
    dx -= lx * std::nearbyint(dx / lx);
    dy -= ly * std::nearbyint(dy / ly);
    worst = std::max({worst, std::fabs(dx) / 1e-4, std::fabs(dy) / 1e-4, std::fabs(b.p.vx[j] - ux - a.p.vx[i]) / 0.2,
                      std::fabs(b.p.vy[j] - uy - a.p.vy[i]) / 0.2, std::fabs(b.p.omega[j] - a.p.omega[i]) * 1e-4 / 0.2});
  }
  EXPECT_LT(worst, 1e-8);  // 8e-11 measured: round-off grown over 6000 steps
}

TEST(Galilean, FixedPowdersMoveAtTheFixedVelocity) {
  // Engine::fixed_vx (boundary.split_drive): Group::Fixed powders move at it in x, not in
  // y, and keep no spin, under any force; 0 keeps them where they are.
  Engine e;
  adhesive_packing(e, 6, 13, true);
  for (std::size_t i = 0; i < 6; ++i) e.p.group[i] = static_cast<std::uint8_t>(Group::Fixed);
  e.init();
  std::vector<double> x0(e.p.size()), y0(e.p.size());
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    x0[e.p.id[i]] = e.p.x[i];
    y0[e.p.id[i]] = e.p.y[i];
  }
  e.fixed_vx = -0.08;
  e.run(500);
  const double lx = e.box.lx();
  std::size_t fixed = 0;
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    if (e.p.group_of(i) != Group::Fixed) continue;
    ++fixed;
    double dx = e.p.x[i] - x0[e.p.id[i]];
    dx -= lx * std::nearbyint(dx / lx);
    EXPECT_NEAR(dx, -0.08 * 500 * 2e-9, 1e-15);
    EXPECT_EQ(e.p.y[i], y0[e.p.id[i]]);
    EXPECT_EQ(e.p.vx[i], -0.08);
    EXPECT_EQ(e.p.omega[i], 0.0);
  }
  EXPECT_EQ(fixed, 6u);
}
