#pragma once
// Small engines for tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "integrate/engine.hpp"

namespace crumble::test {

inline constexpr double rho = 2.48e3;

inline ContactParams paper_contact(double chi, double eta_n, double eta_s, double mu = 0.5) {
  ContactParams c;
  c.hertz = {4.9e9, 0.23};
  c.chi = chi;
  c.eta_n = eta_n;
  c.eta_s = eta_s;
  c.mu = mu;
  return c;
}

// Two powders on the x axis approaching head-on at relative speed v, zero total momentum.
inline void head_on(Engine& e, double a1, double a2, double v, const ContactParams& cp, double dt) {
  e.p = Particles{};
  const double gap = 1e-7;
  e.p.add(0.0, 0.0, a1, 0, 0, 0, Group::Free, rho, 0);
  e.p.add(a1 + a2 + gap, 0.0, a2, 0, 0, 0, Group::Free, rho, 1);
  const double m1 = e.p.mass[0], m2 = e.p.mass[1];
  e.p.vx[0] = v * m2 / (m1 + m2);
  e.p.vx[1] = -v * m1 / (m1 + m2);
  e.box = Box{-1e-3, 1e-3, -1e-3, 1e-3, true};
  e.cp = cp;
  e.set.dt = dt;
  e.set.skin = 2e-5;
  e.init();
}

inline double overlap(const Engine& e, std::size_t a, std::size_t b) {
  double dx = e.p.x[b] - e.p.x[a], dy = e.p.y[b] - e.p.y[a];
  dx += e.box.image_shift_x(dx);
  dy += e.box.image_shift_y(dy);
  return e.p.radius[a] + e.p.radius[b] - std::sqrt(dx * dx + dy * dy);
}

// Random polydisperse dense-ish packing in a periodic box (positions on a jittered grid).
inline void random_packing(Engine& e, int nx, int ny, double a0, double spread, double vsig, unsigned seed,
                           bool periodic_y, double spacing = 2.0, double jitter = 0.15) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, vsig);
  e.p = Particles{};
  const double h = spacing * a0;
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      const double a = a0 * (1.0 + spread * u(rng));
      e.p.add((c + 0.5 + jitter * u(rng)) * h, (r + 0.5 + jitter * u(rng)) * h, a, g(rng), g(rng), 1e3 * g(rng), Group::Free,
              rho, static_cast<std::int64_t>(e.p.size()));
    }
  e.box = Box{0.0, nx * h, 0.0, ny * h, periodic_y};
}

// A random packing (periodic in y, 5 % spread) with adhesion chi = 2 % and friction, its
// contacts given history by `steps` steps of 2 ns.
inline void run_adhesive_packing(Engine& e, int nx, int ny, int steps) {
  random_packing(e, nx, ny, 1e-4, 0.05, 0.05, 7, true, 2.0, 0.02);
  e.cp = paper_contact(2.0, 0.3, 0.3);
  e.set.dt = 2e-9;
  e.set.skin = 2e-5;
  e.init();
  e.run(steps);
}

// Two engines hold the same state bit for bit: powders (ids, positions, velocities,
// spins) and the tangential springs of their contacts (for thread-count identity).
inline void expect_same_state(const Engine& a, const Engine& b) {
  ASSERT_EQ(a.p.size(), b.p.size());
  EXPECT_EQ(a.p.id, b.p.id);
  for (auto v : {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy, &Particles::omega}) {
    const auto& va = a.p.*v;
    const auto& vb = b.p.*v;
    EXPECT_EQ(0, std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)));
  }
  EXPECT_EQ(a.contacts().ds, b.contacts().ds);
}

}  // namespace crumble::test
