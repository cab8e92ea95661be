// The bench systems of `crumble bench`: the packing system is reproducible from its
// seed, has the radii, density and layers it claims, shears as the fracture stage does,
// and gives the same bits on one and two threads.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <numeric>

#include "protocol/bench_system.hpp"
#include "support/engine_builders.hpp"

using namespace crumble;

namespace {
PackingSpec small(int n, std::uint64_t seed = 1) {
  PackingSpec s;
  s.per_row = s.rows = n;
  s.seed = seed;
  return s;
}
}  // namespace

TEST(BenchSystem, PackingIsReproducibleFromItsSeed) {
  Engine a, b, c;
  make_packing_system(a, small(30));
  make_packing_system(b, small(30));
  make_packing_system(c, small(30, 2));
  EXPECT_EQ(a.p.radius, b.p.radius);
  EXPECT_EQ(a.p.x, b.p.x);
  EXPECT_EQ(a.p.y, b.p.y);
  EXPECT_NE(a.p.radius, c.p.radius);
}

TEST(BenchSystem, PackingHasItsRadiiDensityAndLayers) {
  Engine e;
  const PackingSpec s = small(60);
  make_packing_system(e, s);
  const auto& r = e.p.radius;
  const double n = static_cast<double>(r.size());
  const double mean = std::accumulate(r.begin(), r.end(), 0.0) / n;
  double var = 0.0;
  for (const double a : r) var += (a - mean) * (a - mean);
  const double sd = std::sqrt(var / n);
  // Gaussian truncated at 3 sigma: sd = 0.9866 sigma; 3,600 radii give about 1.2 %.
  EXPECT_NEAR(sd / mean, 0.9866 * s.delta / 100.0, 0.05 * s.delta / 100.0);
  // Pitch = mean diameter: the box holds the hexagonal lattice of that pitch.
  const double d = 2.0 * mean, row = 0.5 * std::sqrt(3.0) * d;
  EXPECT_NEAR(e.box.lx(), s.per_row * d, 1e-12 * e.box.lx());
  EXPECT_NEAR(e.box.ly(), (s.rows - 1) * row + d, 1e-12 * e.box.ly());
  // A pair touches when a_i + a_j exceeds the pitch: about 0.5 of the 6 neighbours
  // (the sum of two radii is Gaussian around the mean diameter).
  const double coordination = 2.0 * static_cast<double>(e.touching) / n;
  EXPECT_GT(coordination, 2.4);
  EXPECT_LT(coordination, 3.6);
  // boundary.layer = 2 mean diameters: rows with centres within 2 d of the lowest and
  // highest row, i.e. 3 rows (0, row, 2 row < 2 d) each.
  std::size_t fixed = 0, gray = 0;
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    fixed += e.p.group_of(i) == Group::Fixed;
    gray += e.p.group_of(i) == Group::Rigid;
  }
  EXPECT_EQ(fixed, 3u * s.per_row);
  EXPECT_EQ(gray, 3u * s.per_row);
  EXPECT_TRUE(e.walls.empty());
  EXPECT_DOUBLE_EQ(e.rigid.vx, 0.16);       // V_e of the fracture stage (Table 2)
  EXPECT_DOUBLE_EQ(e.rigid.pressure, 10.0);  // P_1
  EXPECT_TRUE(e.rigid.free_y);
}

TEST(BenchSystem, PackingShearsAndRebuildsItsList) {
  Engine e;
  make_packing_system(e, small(40));
  const std::int64_t steps = 4000;
  e.run(steps);
  // The gray layer moves at V_e: its displacement is the sum of V_e dt.
  EXPECT_NEAR(e.rigid.x_disp, 0.16 * e.set.dt * steps, 1e-9 * e.rigid.x_disp);
  // 4,000 steps move the gray layer by about 2 skins: the list is rebuilt.
  EXPECT_GE(e.rebuilds, 3);
  for (std::size_t i = 0; i < e.p.size(); ++i) ASSERT_TRUE(std::isfinite(e.p.x[i]) && std::isfinite(e.p.y[i]));
}

TEST(BenchSystem, PackingGivesTheSameBitsOnOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    Engine e;
    make_packing_system(e, small(80));  // 6,400 powders: above parallel_min
    e.run(1500);
    return e;
  };
  const int before = omp_get_max_threads();
  const Engine a = run(1), b = run(2);
  omp_set_num_threads(before);
  ASSERT_GT(a.rebuilds, 1);
  crumble::test::expect_same_state(a, b);
  EXPECT_EQ(a.rigid.y_disp, b.rigid.y_disp);
}
