// The automatic time step resolves the fastest contact the inputs allow (issue 26):
// head-on pairs with dt = "auto" against the closed forms of MODEL.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "core/units.hpp"
#include "io/config.hpp"
#include "protocol/sample.hpp"
#include "protocol/setup.hpp"
#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
// The pair of the issue: a particle file with a = 1.1e-4 and 0.9e-4 m.
constexpr double a1 = 1.1e-4, a2 = 0.9e-4;

double reduced_mass() {
  const double m1 = sphere_mass(rho, a1), m2 = sphere_mass(rho, a2);
  return m1 * m2 / (m1 + m2);
}

// A case as a user writes it: the pair flying freely, dt = "auto" unless given.
ParamSet pair_case(double chi, const std::string& dt = "\"auto\"") {
  return parse_config(fmt::format("[contact]\nchi = {}\neta_n = 0.0\neta_s = 0.0\n[time]\ndt = {}\n"
                                  "[[stage]]\ntype = \"free\"\nduration = 1.0e-5\n",
                                  chi, dt),
                      "pair.toml", ".");
}

struct Outcome {
  double dt = 0, contact_time = 0, v_out = 0, dmax = 0;
  bool separated = false;
  std::string reason;
};

// The collision with the step choose_time_step gives the case (times dt_scale), or with
// dt_given. The contact starts and ends where the overlap crosses zero, interpolated
// between steps.
Outcome collide(double v, double chi, double dt_scale = 1.0, double dt_given = 0.0) {
  const auto ps = pair_case(chi);
  const auto cp = paper_contact(chi, 0.0, 0.0);
  Engine probe;
  head_on(probe, a1, a2, v, cp, 1.0);
  Outcome o;
  o.reason = choose_time_step(probe, ps);
  o.dt = dt_given > 0 ? dt_given : probe.set.dt * dt_scale;
  Engine e;
  head_on(e, a1, a2, v, cp, o.dt);
  double d_prev = overlap(e, 0, 1), t_in = -1;
  const long max_steps = static_cast<long>(50e-6 / o.dt);
  for (long s = 0; s < max_steps; ++s) {
    e.step();
    const double d = overlap(e, 0, 1);
    o.dmax = std::max(o.dmax, d);
    if (t_in < 0 && d > 0) t_in = e.time - o.dt * d / (d - d_prev);
    if (t_in >= 0 && d <= 0) {
      o.contact_time = e.time - o.dt * (-d) / (d_prev - d) - t_in;
      o.separated = true;
      break;
    }
    d_prev = d;
  }
  o.v_out = std::fabs(e.p.vx[1] - e.p.vx[0]);  // free flight after the contact
  return o;
}

struct Exact {
  double dmax, v_out, contact_time;
  bool rebounds;
};

// MODEL.md: d_max from (1/2) m* v^2 = (2/5) k_H d_max^(5/2); rebound if d_max >
// (5/2)^(2/3) d0, at sqrt(v^2 - 2 k_H d0^(3/2) d_max / m*). Contact time: the approach,
// 0.4 B(2/5, 1/2) d_max / v, then the departure from rest at d_max under
// k_H (d^(3/2) - d0^(3/2)), by quadrature of dt = dd / speed(d) with d = d_max (1 - s^2).
Exact exact(double v, double chi) {
  const auto cp = paper_contact(chi, 0.0, 0.0);
  const double kH = Hertz::k_H(cp.hertz, a1, a2), ms = reduced_mass();
  const double d0 = 0.01 * chi * (a1 + a2), pull = kH * std::pow(d0, 1.5);
  Exact x{};
  x.dmax = std::pow(5.0 * ms * v * v / (4.0 * kH), 0.4);
  x.rebounds = x.dmax > std::pow(2.5, 2.0 / 3.0) * d0;
  if (!x.rebounds) return x;
  x.v_out = std::sqrt(v * v - 2.0 * pull * x.dmax / ms);
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  double t_out = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5) / n, d = x.dmax * (1 - s * s);
    const double u2 = 2.0 / ms * (0.4 * kH * (std::pow(x.dmax, 2.5) - std::pow(d, 2.5)) - pull * (x.dmax - d));
    t_out += 2.0 * x.dmax * s / std::sqrt(u2) / n;
  }
  x.contact_time = 0.4 * beta * x.dmax / v + t_out;
  return x;
}

// With adhesion: chi scaled with d_max so that every speed rebounds at d_max = 2.39 d0,
// like the issue's case (6 m/s, chi = 0.5: rebound speed 3.412 m/s, 0.57 of the impact).
double rebounding_chi(double v) {
  const double kH = Hertz::k_H(paper_contact(0, 0, 0).hertz, a1, a2), ms = reduced_mass();
  auto dmax = [&](double u) { return std::pow(5.0 * ms * u * u / (4.0 * kH), 0.4); };
  return 0.5 * dmax(v) / dmax(6.0);
}

const double speeds[] = {0.1, 1.0, 3.0, 6.0};
}  // namespace

TEST(AutoTimeStep, TheIssuesImpactReboundsAtTheClosedFormSpeed) {
  // 6 m/s, chi = 0.5: the step before this rule gave 3.288 m/s (-3.6%).
  const Exact x = exact(6.0, 0.5);
  ASSERT_TRUE(x.rebounds);
  EXPECT_NEAR(x.v_out, 3.412, 5e-4);
  const Outcome o = collide(6.0, 0.5);
  ASSERT_TRUE(o.separated);
  EXPECT_NEAR(o.v_out, x.v_out, 5e-3 * x.v_out);
  EXPECT_NEAR(o.contact_time, x.contact_time, 5e-3 * x.contact_time);
  EXPECT_NE(o.reason.find("the adhesion's jump"), std::string::npos) << o.reason;
  EXPECT_NE(o.reason.find("6 m/s (the powders' initial relative speeds)"), std::string::npos) << o.reason;
  std::printf("6 m/s, chi 0.5: dt %.4g s, rebound %.5g m/s (exact %.5g, %+.2f%%), contact time %.5g s (%+.2f%%)\n",
              o.dt, o.v_out, x.v_out, 100 * (o.v_out / x.v_out - 1), o.contact_time,
              100 * (o.contact_time / x.contact_time - 1));
  // The step of the rule before (0.04 of the period at 1% of the diameter, 7.07e-8 s)
  // is off by more than 1% (the issue's file: 3.288 m/s, -3.6%; this start: +5.5%; the
  // sign and size depend on where the steps fall against the turning point).
  const Outcome before = collide(6.0, 0.5, 1.0, 7.0703e-8);
  EXPECT_GT(std::fabs(before.v_out - x.v_out), 0.01 * x.v_out) << before.v_out;
}

TEST(AutoTimeStep, HeadOnPairsWithoutAdhesionMatchHertz) {
  for (double v : speeds) {
    // t_c = 0.8 B(2/5, 1/2) d_max / v; elastic: the rebound speed is the impact speed.
    const double kH = Hertz::k_H(paper_contact(0, 0, 0).hertz, a1, a2);
    const double dmax = std::pow(5.0 * reduced_mass() * v * v / (4.0 * kH), 0.4);
    const double tc = 0.8 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) * dmax / v;
    const Outcome o = collide(v, 0.0);
    ASSERT_TRUE(o.separated) << "v = " << v;
    EXPECT_NEAR(o.v_out, v, 5e-3 * v) << "v = " << v;
    EXPECT_NEAR(o.contact_time, tc, 5e-3 * tc) << "v = " << v;
    EXPECT_NEAR(o.dmax, dmax, 5e-3 * dmax) << "v = " << v;
    std::printf("%g m/s, chi 0: dt %.4g s, rebound %+.3f%%, contact time %+.3f%% (exact %.5g s)\n", v, o.dt,
                100 * (o.v_out / v - 1), 100 * (o.contact_time / tc - 1), tc);
  }
  // At 6 m/s d_max = 2.39e-6 m is beyond the rest overlap (1% of 1.8e-4 m): it sets dt.
  EXPECT_NE(collide(6.0, 0.0).reason.find("set by Hertz's d_max at 6 m/s"), std::string::npos);
  EXPECT_NE(collide(0.1, 0.0).reason.find("set by 1% of the diameter"), std::string::npos);
}

TEST(AutoTimeStep, HeadOnPairsWithAdhesionMatchTheDepartureBranch) {
  for (double v : speeds) {
    const double chi = rebounding_chi(v);
    const Exact x = exact(v, chi);
    ASSERT_TRUE(x.rebounds);
    const Outcome o = collide(v, chi);
    ASSERT_TRUE(o.separated) << "v = " << v;
    EXPECT_NEAR(o.v_out, x.v_out, 5e-3 * x.v_out) << "v = " << v << ", chi = " << chi;
    EXPECT_NEAR(o.contact_time, x.contact_time, 5e-3 * x.contact_time) << "v = " << v << ", chi = " << chi;
    std::printf(
        "%g m/s, chi %.4g: dt %.4g s, rebound %.5g m/s (exact %.5g, %+.3f%%), contact time %+.3f%% (exact %.5g s)\n", v,
        chi, o.dt, o.v_out, x.v_out, 100 * (o.v_out / x.v_out - 1), 100 * (o.contact_time / x.contact_time - 1),
        x.contact_time);
  }
}

TEST(AutoTimeStep, SlowerPairsAreCapturedAsTheClosedFormSays) {
  // chi = 0.5: d_max < (5/2)^(2/3) d0 at 0.1, 1 and 3 m/s, so the pair stays together.
  for (double v : {0.1, 1.0, 3.0}) {
    ASSERT_FALSE(exact(v, 0.5).rebounds);
    const Outcome o = collide(v, 0.5);
    EXPECT_FALSE(o.separated) << "v = " << v;
  }
}

TEST(AutoTimeStep, HalvingTheAutoStepMovesTheResultsLessThanTheTolerance) {
  for (double v : speeds)
    for (double chi : {0.0, rebounding_chi(v)}) {
      const Outcome a = collide(v, chi), b = collide(v, chi, 0.5);
      ASSERT_TRUE(a.separated && b.separated);
      EXPECT_LT(std::fabs(a.v_out - b.v_out), 5e-3 * b.v_out) << "v = " << v << ", chi = " << chi;
      EXPECT_LT(std::fabs(a.contact_time - b.contact_time), 5e-3 * b.contact_time) << "v = " << v << ", chi = " << chi;
      std::printf("%g m/s, chi %.4g: halving dt moves the rebound speed %.3f%%, the contact time %.3f%%\n", v, chi,
                  100 * std::fabs(a.v_out / b.v_out - 1), 100 * std::fabs(a.contact_time / b.contact_time - 1));
    }
}

TEST(AutoTimeStep, AGivenStepTooCoarseWarnsNamingTheSpeed) {
  Engine e;
  head_on(e, a1, a2, 6.0, paper_contact(0.5, 0.0, 0.0), 1.0);
  // The step of the rule before issue 26: 0.04 of the period at 1% of the diameter.
  const std::string given = choose_time_step(e, pair_case(0.5, "7.07e-8"));
  EXPECT_DOUBLE_EQ(e.set.dt, 7.07e-8);
  EXPECT_NE(given.find("\nwarning: pair.toml:"), std::string::npos) << given;
  EXPECT_NE(given.find("time.dt = 7.07e-08 s is coarser than"), std::string::npos) << given;
  EXPECT_NE(given.find("contacts at 6 m/s (the powders' initial relative speeds)"), std::string::npos) << given;
  // A fine enough step says nothing more.
  const std::string fine = choose_time_step(e, pair_case(0.5, "1e-9"));
  EXPECT_EQ(fine.find("warning"), std::string::npos) << fine;
}

TEST(AutoTimeStep, ThePapersGentleRunsKeepTheirStep) {
  // The rule before issue 26, for the grid cases: the smallest pair at max(2 d0, 1% of
  // the diameter). Their fastest approach (2 x the piston's 1 m/s) overlaps less.
  for (const char* name : {"quick.toml", "paper.toml"})
    for (double delta : {0.0, 3.0}) {
      ParamSet ps = load_config((std::filesystem::path(CRUMBLE_SOURCE_DIR) / "examples" / name).string());
      apply_override(ps, fmt::format("sample.delta={}", delta));
      Sample smp = make_sample(sample_spec(ps));
      Engine e;
      e.p = std::move(smp.p);
      e.cp = contact_params(ps);
      e.walls = closing_walls(smp.box.ylo, smp.box.yhi);
      const std::string why = choose_time_step(e, ps);
      const double amin = *std::min_element(e.p.radius.begin(), e.p.radius.end());
      // (the old code's operations, in its order: the same bits or none)
      const double d0 = PaperAdhesion::d0(e.cp.chi, amin, amin);
      const double dref = std::max(2.0 * d0, 0.01 * 1.0 * 2.0 * amin);
      const double keff = 1.5 * Hertz::k_H(e.cp.hertz, amin, amin) * std::sqrt(dref);
      const double mstar = 0.5 * sphere_mass(ps.real("material.rho"), amin);
      const double old_dt = 0.04 * (2.0 * pi * std::sqrt(mstar / keff));
      EXPECT_EQ(e.set.dt, old_dt) << name << ", delta " << delta << ": " << why;
      EXPECT_NE(why.find("set by 2 x d0"), std::string::npos) << why;
      EXPECT_NE(why.find("fastest approach 2 m/s (2 x stage.compress.wall_vmax)"), std::string::npos) << why;
    }
}
