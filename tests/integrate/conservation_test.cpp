// Conservation laws in a dense periodic packing.
#include <gtest/gtest.h>

#include <cmath>

#include "protocol/bench_system.hpp"
#include "support/engine_builders.hpp"

using namespace crumble;

TEST(Conservation, EnergyBoundedWithoutDampingOrFriction) {
  // Hertz contacts only (no damping, no friction, no adhesion): KE + (2/5) k_H d^(5/2)
  // is conserved by velocity Verlet up to O(dt^2) fluctuations; no drift allowed.
  Engine e;
  BenchSpec s;
  s.per_row = 30;
  s.rows = 30;
  s.dt = 2e-8;
  make_bench_system(e, s);
  e.cp.eta_n = e.cp.eta_s = 0.0;
  e.cp.mu = 0.0;
  e.init();
  const auto e0 = e.energies();
  const double E0 = e0.kinetic + e0.elastic;
  ASSERT_GT(e0.elastic, 0.0);
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    e.run(250);
    const auto en = e.energies();
    worst = std::max(worst, std::fabs(en.kinetic + en.elastic - E0) / E0);
  }
  EXPECT_LT(worst, 2e-4) << "relative energy error over 10,000 steps";
  EXPECT_GT(e.rebuilds, 1);  // the lists were rebuilt along the way (history carried)
}

TEST(Conservation, MomentumToRoundOff) {
  // With friction, damping and adhesion, pair forces are equal and opposite: total
  // momentum stays at its initial (zero) value to round-off.
  Engine e;
  BenchSpec s;
  s.per_row = 30;
  s.rows = 30;
  s.chi = 2.0;
  make_bench_system(e, s);
  double scale = 0.0;
  for (std::size_t i = 0; i < e.p.size(); ++i) scale += e.p.mass[i] * std::hypot(e.p.vx[i], e.p.vy[i]);
  const auto p0 = e.momentum();
  e.run(3000);
  const auto p1 = e.momentum();
  EXPECT_NEAR(p1[0], p0[0], 1e-13 * scale);
  EXPECT_NEAR(p1[1], p0[1], 1e-13 * scale);
  // Angular momentum is not checked: with periodic images it is not conserved.
}
