// Two spheres head-on in LAMMPS with pair_style crumble against the closed forms of
// docs/model.md that crumble's own tests use (tests/integrate/auto_time_step_test.cpp):
// Hertz contact time and rebound, the adhesion's capture threshold and rebound speed.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "contact/contact_law.hpp"
#include "core/units.hpp"
#include "lmp_session.hpp"

using namespace crumble;
using crumble::lmptest::Session;

namespace {
constexpr double a1 = 1.1e-4, a2 = 0.9e-4, rho = 2.48e3;

double reduced_mass() {
  const double m1 = sphere_mass(rho, a1), m2 = sphere_mass(rho, a2);
  return m1 * m2 / (m1 + m2);
}
double k_H() { return Hertz::k_H(HertzParams{}, a1, a2); }
// (1/2) m* v^2 = (2/5) k_H d_max^(5/2).
double hertz_dmax(double v) { return std::pow(5.0 * reduced_mass() * v * v / (4.0 * k_H()), 0.4); }
double beta() { return std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9); }
double hertz_time(double v) { return 0.8 * beta() * hertz_dmax(v) / v; }
// The chi at which the largest overlap is the capture threshold (5/2)^(2/3) d0.
double capture_chi(double v) { return 100.0 * hertz_dmax(v) * std::pow(0.4, 2.0 / 3.0) / (a1 + a2); }

struct Exact {
  double v_out, contact_time;
};
// Without damping: rebound at sqrt(v^2 - 2 k_H d0^1.5 d_max / m*); contact time: the
// Hertz approach, 0.4 B(2/5, 1/2) d_max / v, then the departure from d_max under
// k_H (d^1.5 - d0^1.5), by quadrature with d = d_max (1 - s^2).
Exact exact(double v, double chi) {
  const double ms = reduced_mass(), kH = k_H(), dmax = hertz_dmax(v);
  const double d0 = 0.01 * chi * (a1 + a2), pull = kH * std::pow(d0, 1.5);
  Exact x{std::sqrt(v * v - 2.0 * pull * dmax / ms), 0.0};
  double t_out = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5) / n, d = dmax * (1.0 - s * s);
    const double u2 = 2.0 / ms * (0.4 * kH * (std::pow(dmax, 2.5) - std::pow(d, 2.5)) - pull * (dmax - d));
    t_out += 2.0 * dmax * s / std::sqrt(u2) / n;
  }
  x.contact_time = 0.4 * beta() * dmax / v + t_out;
  return x;
}

struct Outcome {
  double contact_time = 0, v_out = 0, dmax = 0;
  bool separated = false;
};

// The pair along x at relative speed v, steps of t_c / 2000, for 12 t_c in one run:
// fix vector records the overlap and the relative speed after every step (the log
// holds the commands and two thermo lines, not a run per step).
Outcome collide(double v, double chi, const std::string& branch, int dim) {
  Session s(fmt::format("log_two_body_{}d.lammps", dim));
  const double tc = hertz_time(v), dt = tc / 2000.0, gap = 2.0 * v * dt;
  const int steps = 24000;
  s.run(
      fmt::format("units si\ndimension {}\natom_style sphere\natom_modify map array\nnewton off\ncomm_modify vel yes\n"
                  "boundary p p p\nregion b block -1e-3 1e-3 -1e-3 1e-3 -1e-3 1e-3\ncreate_box 1 b\n"
                  "create_atoms 1 single {:.17g} 0 0\ncreate_atoms 1 single {:.17g} 0 0\n"
                  "set atom 1 diameter {:.17g} density {}\nset atom 2 diameter {:.17g} density {}\n"
                  "velocity all set 0 0 0\nset atom 1 vx {:.17g}\nset atom 2 vx {:.17g}\n"
                  "pair_style crumble chi {:.17g} eta_n 0 eta_s 0 branch {}\npair_coeff * *\n"
                  "neighbor 1e-5 bin\ntimestep {:.17g}\nfix 1 all nve/sphere\n{}"
                  "variable d equal {:.17g}-(x[2]-x[1])\nvariable u equal vx[2]-vx[1]\n"
                  "fix rec all vector 1 v_d v_u\nrun {} post no\n",
                  dim, -a1 - gap / 2, a2 + gap / 2, 2 * a1, rho, 2 * a2, rho, v / 2, -v / 2, chi, branch, dt,
                  dim == 2 ? "fix 2 all enforce2d\n" : "", a1 + a2, steps));
  LAMMPS_NS::Fix* rec = s.lmp->modify->fix[s.lmp->modify->find_fix("rec")];
  // Row k: after k steps (row 0: the setup).
  EXPECT_EQ(rec->size_array_rows, steps + 1);
  Outcome o;
  double d_prev = rec->compute_array(0, 0), t = 0, t_in = -1;
  for (int k = 1; k < rec->size_array_rows; ++k) {
    t += dt;
    const double d = rec->compute_array(k, 0);
    o.dmax = std::max(o.dmax, d);
    o.v_out = std::fabs(rec->compute_array(k, 1));
    if (t_in < 0 && d > 0) t_in = t - dt * d / (d - d_prev);
    if (t_in >= 0 && d <= 0) {
      o.contact_time = t - dt * (-d) / (d_prev - d) - t_in;
      o.separated = true;
      break;
    }
    d_prev = d;
  }
  return o;
}
}  // namespace

TEST(LammpsTwoBody, HertzContactTimeAndElasticRebound) {
  for (int dim : {2, 3})
    for (double v : {0.1, 1.0, 5.0}) {
      const double tc = hertz_time(v), dm = hertz_dmax(v);
      const Outcome o = collide(v, 0.0, "unloading", dim);
      ASSERT_TRUE(o.separated) << dim << "D, v = " << v;
      EXPECT_NEAR(o.contact_time, tc, 1e-3 * tc) << dim << "D, v = " << v;
      EXPECT_NEAR(o.v_out, v, 1e-4 * v) << dim << "D, v = " << v;
      EXPECT_NEAR(o.dmax, dm, 1e-4 * dm) << dim << "D, v = " << v;
      std::printf("%dD v %g m/s: contact time %.6g s (exact %.6g, %+.2e), rebound %+.2e, d_max %+.2e\n", dim, v,
                  o.contact_time, tc, o.contact_time / tc - 1, o.v_out / v - 1, o.dmax / dm - 1);
    }
}

TEST(LammpsTwoBody, AdhesiveReboundSpeedAndContactTime) {
  // chi with d_max = 2.39 d0 (crumble's AutoTimeStep case: 0.57 of the impact speed).
  for (const char* branch : {"velocity", "unloading"})
    for (int dim : {2, 3}) {
      const double v = 1.0, chi = 0.5 * hertz_dmax(v) / hertz_dmax(6.0);
      const Exact x = exact(v, chi);
      const Outcome o = collide(v, chi, branch, dim);
      ASSERT_TRUE(o.separated) << branch << " " << dim << "D";
      EXPECT_NEAR(o.v_out, x.v_out, 2e-3 * x.v_out) << branch << " " << dim << "D";
      EXPECT_NEAR(o.contact_time, x.contact_time, 2e-3 * x.contact_time) << branch << " " << dim << "D";
      std::printf("%s %dD chi %.4g: rebound %.6g m/s (exact %.6g, %+.2e), contact time %.6g s (exact %.6g, %+.2e)\n",
                  branch, dim, chi, o.v_out, x.v_out, o.v_out / x.v_out - 1, o.contact_time, x.contact_time,
                  o.contact_time / x.contact_time - 1);
    }
}

TEST(LammpsTwoBody, CaptureThreshold) {
  // d_max > (5/2)^(2/3) d0 rebounds, below it the pair stays captured.
  const double v = 1.0, chi_c = capture_chi(v);
  for (const char* branch : {"velocity", "unloading"}) {
    const Outcome below = collide(v, 0.97 * chi_c, branch, 3);
    ASSERT_TRUE(below.separated) << branch;
    const double vx = exact(v, 0.97 * chi_c).v_out;
    EXPECT_NEAR(below.v_out, vx, 1e-2 * vx) << branch;
    const Outcome above = collide(v, 1.03 * chi_c, branch, 3);
    EXPECT_FALSE(above.separated) << branch << ": still in contact after 12 Hertz contact times";
    std::printf("%s: chi_c %.5g; at 0.97 chi_c rebound %.5g m/s (exact %.5g, %+.2e); at 1.03 chi_c captured: %s\n",
                branch, chi_c, below.v_out, vx, below.v_out / vx - 1, above.separated ? "no" : "yes");
  }
}
