// Reflection symmetry of the contact law and of Engine::mirror_y (boundary.mirror): a
// packing reflected in y evolves as the reflection of the packing (x, vx the same; y
// reflected; vy and spins reversed), with friction, adhesion and tangential history.
#include <gtest/gtest.h>

#include <cmath>

#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

TEST(Mirror, AReflectedPackingEvolvesAsTheReflection) {
  Engine a;
  random_packing(a, 10, 10, 1e-4, 0.05, 0.2, 11, false, 2.0, 0.02);
  a.cp = paper_contact(2.0, 0.3, 0.3, 0.5);
  a.set.dt = 2e-9;
  a.set.skin = 2e-5;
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
