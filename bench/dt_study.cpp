// Time-step convergence, two-body part (issue: the auto time step's safety factor).
// Head-on collisions of two mean powders (a = 1e-4 m, Table 1) with dt = safety x the
// auto rule's period at chi = 1 (overlap 2 d0 = 4e-6 m), at impact speeds whose
// undamped largest overlap is d_ref/4, d_ref and 2 d_ref:
//   - no damping, no adhesion: contact time against 0.8 B(2/5, 1/2) d_max / v and
//     rebound speed against the impact speed (exact results);
//   - Table 1 damping and chi = 1 adhesion (the paper's law, velocity rule): rebound
//     speed against the same collision at safety 0.0025 (the converged reference).
// Prints one line per (speed, safety).  Usage: crumble_dt_study
#include <cmath>
#include <cstdio>

#include "integrate/engine.hpp"
#include "integrate/time_step.hpp"

using namespace crumble;

namespace {
constexpr double a = 1e-4, rho = 2.48e3;

struct Outcome {
  double contact_time = 0, v_out = 0;
  bool separated = false;
};

Outcome collide(double v, const ContactParams& cp, double dt) {
  Engine e;
  const double gap = 1e-8;
  e.p.add(0.0, 0.0, a, 0.5 * v, 0, 0, Group::Free, rho, 0);
  e.p.add(2 * a + gap, 0.0, a, -0.5 * v, 0, 0, Group::Free, rho, 1);
  e.box = Box{-1e-3, 1e-3, -1e-3, 1e-3, true};
  e.cp = cp;
  e.set.dt = dt;
  e.set.skin = 2e-5;
  e.init();
  Outcome o;
  bool touched = false;
  for (long s = 0; s < 100000000L; ++s) {
    e.step();
    const double d = 2 * a - std::fabs(e.p.x[1] - e.p.x[0]);
    if (d > 0) {
      touched = true;
      o.contact_time += dt;
    } else if (touched) {
      o.separated = true;
      break;
    }
    if (e.time > 1e-3) break;  // captured
  }
  o.v_out = e.p.vx[1] - e.p.vx[0];
  return o;
}
}  // namespace

int main() {
  ContactParams cp;
  cp.hertz = {4.9e9, 0.23};
  cp.chi = 1.0;
  cp.eta_n = 8e-5;
  cp.eta_s = 5e-5;
  Particles two;
  two.add(0, 0, a, 0, 0, 0, Group::Free, rho, 0);
  TimeStepRule r;
  r.safety = 1.0;  // dt = period
  const auto rule = auto_time_step(two, cp, rho, r);
  const double kH = Hertz::k_H(cp.hertz, a, a), m = 4.0 / 3.0 * M_PI * rho * a * a * a, ms = 0.5 * m;
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  std::printf("# period of the auto rule %.4g s at overlap %.3g m; dt = safety x period\n", rule.period, rule.overlap);
  std::printf("# %-9s %-8s %-11s %-14s %-14s %-14s\n", "d_max/d_ref", "safety", "dt [s]", "err t_c (el.)",
              "err v_out (el.)", "err v_out (paper law)");
  ContactParams elastic = cp;
  elastic.chi = 0, elastic.eta_n = 0, elastic.eta_s = 0;
  for (double frac : {0.25, 1.0, 2.0}) {
    const double dmax = frac * rule.overlap;
    const double v = std::sqrt(4.0 * kH * std::pow(dmax, 2.5) / (5.0 * ms));
    const double tc = 0.8 * beta * dmax / v;
    const Outcome ref = collide(v, cp, 0.0025 * rule.period);
    for (double s : {0.005, 0.01, 0.02, 0.04, 0.08}) {
      const double dt = s * rule.period;
      const Outcome el = collide(v, elastic, dt), pl = collide(v, cp, dt);
      const double err_paper = ref.separated && pl.separated ? std::fabs(pl.v_out - ref.v_out) / std::fabs(ref.v_out)
                               : ref.separated != pl.separated ? 1.0 : 0.0;  // 0: both captured
      std::printf("  %-11.3g %-8.3g %-11.4g %-14.3e %-14.3e %-14.3e%s\n", frac, s, dt, std::fabs(el.contact_time - tc) / tc,
                  std::fabs(std::fabs(el.v_out) - v) / v, err_paper, ref.separated ? "" : " (captured)");
    }
  }
  return 0;
}
