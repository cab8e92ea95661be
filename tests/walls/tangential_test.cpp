// Tangential contact: sliding at the Coulomb limit, sticking and springing back.
#include <gtest/gtest.h>

#include <cmath>

#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
constexpr double a = 1e-4;

// A fixed row of powders along x at y = 0 and one rigid (gray) powder resting on the
// powder at x = 0, pressed down by `load` newtons, moved sideways at vx.
void slider(Engine& e, double load, double eta_s) {
  e.p = Particles{};
  const int n = 10;
  for (int k = 0; k < n; ++k) e.p.add((k - n / 2) * 2 * a, 0.0, a, 0, 0, 0, Group::Fixed, rho, k);
  e.cp = paper_contact(0.0, 8e-5, eta_s);
  const double d_eq = std::pow(load / Hertz::k_H(e.cp.hertz, a, a), 2.0 / 3.0);  // at rest under the load
  e.p.add(0.0, 2 * a - d_eq, a, 0, 0, 0, Group::Rigid, rho, n);
  e.box = Box{-n * a, n * a, -1e-3, 1e-3, true};
  e.set.dt = 2e-9;
  e.set.skin = 2e-5;
  e.init();
  e.rigid.pressure = load / e.box.lx();
  e.rigid.free_y = true;
}

// The single listed (fixed, rigid) pair that is touching.
std::size_t touching_pair(const Engine& e) {
  const auto& cl = e.contacts();
  for (std::size_t k = 0; k < cl.size(); ++k)
    if (cl.touching[k]) return k;
  return cl.size();
}

double normal_force(const Engine& e, std::size_t k) {
  // |F| and f_s give f_n; the pair force on i is -f_n n + f_s t.
  const auto& cl = e.contacts();
  return std::sqrt(cl.fx[k] * cl.fx[k] + cl.fy[k] * cl.fy[k] - cl.fs[k] * cl.fs[k]);
}
}  // namespace

TEST(Tangential, SlidesAtTheCoulombLimit) {
  Engine e;
  const double load = 0.05;  // N
  slider(e, load, 5e-5);
  e.run(2000);
  e.rigid.vx = 0.25;  // stick limit mu d / s = 1.9e-6 m is passed after 3,800 steps
  double ratio_sum = 0;
  int samples = 0;
  for (int k = 0; k < 6000; ++k) {
    e.step();
    const std::size_t c = touching_pair(e);
    ASSERT_LT(c, e.contacts().size());
    const double fn = normal_force(e, c), fs = std::fabs(e.contacts().fs[c]);
    EXPECT_LE(fs, 0.5 * fn * (1 + 1e-12));
    if (k > 4500) {  // past the stick displacement mu d / s, the contact slides
      ratio_sum += fs / fn;
      ++samples;
    }
  }
  EXPECT_NEAR(ratio_sum / samples, 0.5, 1e-9);  // exactly at the cap every step
  // The drag on the gray body over its vertical load: (mu - tan t)/(1 + mu tan t), t the
  // tilt of the contact normal (the body has slid 1.5e-6 m over a powder of radius 1e-4 m).
  double xr = 0, yr = 0, xf = 0, yf = 0;
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    if (e.p.id[i] == 10) xr = e.p.x[i], yr = e.p.y[i];
    if (e.p.id[i] == 5) xf = e.p.x[i], yf = e.p.y[i];
  }
  const double tn = (xr - xf) / (yr - yf);
  ASSERT_GT(tn, 0.005);
  EXPECT_NEAR(std::fabs(e.rigid.fx) / e.rigid.fy, (0.5 - tn) / (1 + 0.5 * tn), 1e-3);
}

TEST(Tangential, SticksBelowTheLimitAndSpringsBack) {
  Engine e;
  const double load = 0.05;
  slider(e, load, 0.0);
  e.run(2000);
  const std::size_t c0 = touching_pair(e);
  const double fn = normal_force(e, c0);
  // Shear by delta = 0.3 of the stick limit mu d / s, at constant speed.
  const auto& cl = e.contacts();
  const double kH = cl.kh[c0];
  const double dn = std::cbrt(fn / kH * fn / kH);  // Hertz overlap for fn: (fn/kH)^(2/3)
  const double Ks = 0.41 * kH * std::sqrt(dn);
  const double limit = 0.5 * fn / Ks;
  const double v = 0.1;
  const auto nsteps = static_cast<long>(0.3 * limit / v / e.set.dt);
  e.rigid.vx = v;
  e.run(nsteps);
  e.rigid.vx = 0.0;
  e.run(10);
  const std::size_t c1 = touching_pair(e);
  const double delta = nsteps * e.set.dt * v;
  const double first_push = cl.ds[c1];
  EXPECT_NEAR(std::fabs(first_push), delta, 1e-3 * delta);  // stuck: history is the whole displacement
  EXPECT_NEAR(std::fabs(cl.fs[c1]), Ks * delta, 0.02 * Ks * delta);
  // Move back: the spring unloads to zero (no slip happened).
  e.rigid.vx = -v;
  e.run(nsteps);
  e.rigid.vx = 0.0;
  e.run(10);
  const std::size_t c2 = touching_pair(e);
  EXPECT_LT(std::fabs(cl.ds[c2]), 1e-3 * delta);
  EXPECT_LT(std::fabs(cl.fs[c2]), 1e-3 * Ks * delta);

  // Past the limit and back: forward 1.2 limits (0.2 slip, spring at the limit), back
  // 1.2 limits: the spring ends at -0.2 limits instead of zero.
  e.rigid.vx = v;
  e.run(4 * nsteps);
  e.rigid.vx = -v;
  e.run(4 * nsteps);
  e.rigid.vx = 0.0;
  e.run(10);
  const std::size_t c3 = touching_pair(e);
  EXPECT_NEAR(std::fabs(cl.ds[c3]), 0.2 * limit, 0.02 * limit);
  EXPECT_LT(cl.ds[c3] * first_push, 0.0);  // opposite to the first push
}
