// Flat walls: the force on a wall sums only the powders near it (picked at each list
// rebuild, again when the wall has moved half a skin); it must equal the sum over
// every free powder while a piston drives a compaction through a random packing.
#include <gtest/gtest.h>

#include <cmath>

#include "support/engine_builders.hpp"
#include "walls/flat_wall.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
struct WallSum {
  double force = 0.0;
  std::uint32_t contacts = 0;
};

// Every free powder, in index order: what the wall's sum must be.
WallSum brute_force(const Engine& e, const FlatWall& w) {
  WallSum s;
  const double sign = w.top ? 1.0 : -1.0;
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    if (e.p.group_of(i) != Group::Free) continue;
    const double d = w.top ? e.p.y[i] + e.p.radius[i] - w.y : w.y - (e.p.y[i] - e.p.radius[i]);
    if (d <= 0.0) continue;
    const double kH = Hertz::k_H_wall(e.cp.hertz, e.p.radius[i]);
    s.force += NormalDamping::f_in(Hertz::elastic(kH, d, std::sqrt(d)), e.cp.eta_n, sign * (e.p.vy[i] - w.vy));
    ++s.contacts;
  }
  return s;
}
}  // namespace

TEST(FlatWall, NearPowdersGiveTheFullSumUnderAFastPiston) {
  Engine e;
  const double a0 = 1e-4;
  random_packing(e, 24, 24, a0, 0.2, 0.05, 11, false, 3.0, 0.05);
  // No normal damping: the wall's sum is then a function of the positions alone, which
  // step() leaves as they were when it was taken (the last half kick changes velocities).
  e.cp = paper_contact(1.0, 0.0, 5e-5);
  e.set.dt = 5e-9;
  e.set.skin = 0.2 * a0;
  e.walls = closing_walls(e.box.ylo, e.box.yhi);
  FlatWall& top = e.walls[1];
  top.movable = true;
  top.mass = 1e-6;
  top.pressure = 200.0;  // N/m: drives the piston into the packing
  top.vmax = 2.0;      // m/s: a wall step of 1e-8 m, half a skin (1e-5 m) in 1000 steps
  e.init();
  const double y_start = top.y;
  const auto rebuilds0 = e.rebuilds;
  std::uint64_t touching_steps = 0;
  for (int k = 0; k < 40000; ++k) {
    e.step();
    for (const auto& w : e.walls) {
      const WallSum s = brute_force(e, w);
      ASSERT_EQ(w.contacts, s.contacts) << "step " << k << (w.top ? " top" : " bottom");
      ASSERT_EQ(w.contact_force, s.force) << "step " << k << (w.top ? " top" : " bottom");
      touching_steps += w.contacts > 0 ? 1 : 0;
    }
  }
  // The case tests something: the piston travelled many skins, the list was rebuilt,
  // and powders pressed on the walls for most of the run.
  EXPECT_GT(y_start - top.y, 10 * e.set.skin);
  EXPECT_GT(e.rebuilds - rebuilds0, 20);
  EXPECT_GT(touching_steps, 10000u);
}
