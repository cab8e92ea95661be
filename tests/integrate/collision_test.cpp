// Two-body collisions against exact results (MODEL.md "Closed-form consequences").
#include <gtest/gtest.h>

#include <cmath>

#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
constexpr double a1 = 1e-4, a2 = 0.7e-4;

struct Outcome {
  double contact_time = 0;  // total time with d > 0 [s]
  double dmax = 0;          // largest overlap [m]
  double v_out = 0;         // relative separation speed after contact [m/s]
  bool separated = false;
};

Outcome collide(double v, const ContactParams& cp, double dt, double max_time) {
  Engine e;
  head_on(e, a1, a2, v, cp, dt);
  Outcome o;
  bool touched = false;
  const auto steps = static_cast<long>(max_time / dt);
  for (long s = 0; s < steps; ++s) {
    e.step();
    const double d = overlap(e, 0, 1);
    if (d > 0) {
      touched = true;
      o.contact_time += dt;
      o.dmax = std::max(o.dmax, d);
    } else if (touched) {
      o.separated = true;
      break;
    }
  }
  // Relative speed; a few more steps are free flight, so it is exact now.
  o.v_out = std::fabs(e.p.vx[1] - e.p.vx[0]);
  return o;
}

double reduced_mass() {
  const double m1 = 4.0 / 3.0 * M_PI * rho * a1 * a1 * a1, m2 = 4.0 / 3.0 * M_PI * rho * a2 * a2 * a2;
  return m1 * m2 / (m1 + m2);
}
}  // namespace

TEST(Collision, HertzContactTimeAndElasticRebound) {
  // No damping, no adhesion: m* x'' = -k_H x^(3/2). d_max = (5 m* v^2 / (4 k_H))^(2/5),
  // t_c = (d_max / v) * 2 int_0^1 (1 - u^(5/2))^(-1/2) du = 0.8 B(2/5, 1/2) d_max / v.
  const auto cp = paper_contact(0.0, 0.0, 0.0);
  const double v = 1.0, dt = 1e-10;
  const double kH = Hertz::k_H(cp.hertz, a1, a2), ms = reduced_mass();
  const double dmax = std::pow(5.0 * ms * v * v / (4.0 * kH), 0.4);
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const double tc = 0.8 * beta * dmax / v;
  const auto o = collide(v, cp, dt, 10 * tc);
  ASSERT_TRUE(o.separated);
  // Tolerance: the contact time is counted in whole steps (dt/t_c ~ 1e-4).
  EXPECT_NEAR(o.contact_time, tc, 2e-3 * tc);
  EXPECT_NEAR(o.dmax, dmax, 1e-3 * dmax);
  EXPECT_NEAR(o.v_out, v, 1e-5 * v);  // elastic: rebound speed equals impact speed
}

TEST(Collision, AdhesionCaptureThreshold) {
  // Without damping a pair rebounds only if d_max > (5/2)^(2/3) d0; then
  // v_out = sqrt(v^2 - 2 k_H d0^(3/2) d_max / m*).
  const double chi = 2.0;
  const auto cp = paper_contact(chi, 0.0, 0.0);
  const double kH = Hertz::k_H(cp.hertz, a1, a2), ms = reduced_mass();
  const double d0 = 0.01 * chi * (a1 + a2);
  const double dthr = std::pow(2.5, 2.0 / 3.0) * d0;
  const double vthr = std::sqrt(4.0 * kH * std::pow(dthr, 2.5) / (5.0 * ms));  // impact speed reaching d_thr
  for (double f : {0.9, 0.97}) {
    const double v = f * vthr;
    const auto o = collide(v, cp, 2e-10, 4e-5);
    EXPECT_FALSE(o.separated) << "captured expected at v = " << v << " (threshold " << vthr << ")";
    EXPECT_LT(o.dmax, dthr);
  }
  for (double f : {1.03, 1.3, 2.0}) {
    const double v = f * vthr;
    const auto o = collide(v, cp, 2e-10, 4e-5);
    ASSERT_TRUE(o.separated) << "rebound expected at v = " << v;
    const double dmax = std::pow(5.0 * ms * v * v / (4.0 * kH), 0.4);
    const double vout = std::sqrt(v * v - 2.0 * kH * std::pow(d0, 1.5) * dmax / ms);
    EXPECT_NEAR(o.dmax, dmax, 1e-3 * dmax);
    // Tolerance: the switch to the departing branch happens within one step of d_max.
    EXPECT_NEAR(o.v_out, vout, 5e-3 * vout) << "v = " << v;
  }
}

TEST(Collision, DampedRestitutionMatchesDirectIntegration) {
  // m* x'' = -max(0, k_H x^(3/2) + eta_n x'), integrated here by RK4 at high resolution.
  const double eta = 8e-5, v = 0.5;
  const auto cp = paper_contact(0.0, eta, 0.0);
  const double kH = Hertz::k_H(cp.hertz, a1, a2), ms = reduced_mass();
  auto acc = [&](double x, double xd) { return x > 0 ? -std::max(0.0, kH * std::pow(x, 1.5) + eta * xd) / ms : 0.0; };
  double x = 0, xd = v;
  const double h = 1e-12;
  do {
    const double k1x = xd, k1v = acc(x, xd);
    const double k2x = xd + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, xd + 0.5 * h * k1v);
    const double k3x = xd + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, xd + 0.5 * h * k2v);
    const double k4x = xd + h * k3v, k4v = acc(x + h * k3x, xd + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    xd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  } while (x > 0 || xd > 0);
  const double e_exact = -xd / v;
  ASSERT_GT(e_exact, 0.5);
  ASSERT_LT(e_exact, 0.999);
  const auto o = collide(v, cp, 1e-10, 1e-4);
  ASSERT_TRUE(o.separated);
  EXPECT_NEAR(o.v_out / v, e_exact, 2e-3) << "exact restitution " << e_exact;
}
