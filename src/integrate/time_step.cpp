#include "integrate/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "core/units.hpp"

namespace crumble {

double hertz_max_overlap(double kH, double mstar, double v) { return std::pow(1.25 * mstar * v * v / kH, 0.4); }

namespace {
// A pair the smallest powder can form: (a_min, a).
struct PairOf {
  double kH, mstar, pull, d0;
};

// The smallest powder against 9 radii from a_min to a_max: the heaviest partner gives the
// largest d_max, the smallest pair the shortest period (m*/k_H grows with a).
std::vector<PairOf> pairs_of_smallest(const Particles& p, const ContactParams& cp, double rho) {
  const auto [mn, mx] = std::minmax_element(p.radius.begin(), p.radius.end());
  const double amin = *mn, amax = *mx, mmin = sphere_mass(rho, amin);
  std::vector<PairOf> out;
  for (int k = 0; k <= 8; ++k) {
    const double a = k == 8 ? amax : amin + (amax - amin) * k / 8.0, m = sphere_mass(rho, a);
    const double kH = Hertz::k_H(cp.hertz, amin, a), d0 = PaperAdhesion::d0(cp.chi, amin, a);
    out.push_back({kH, mmin * m / (mmin + m), PaperAdhesion::pull(kH, d0), d0});
    if (amax == amin) break;
  }
  return out;
}

struct Bound {
  double dt;
  std::string what;
};

// The adhesion-jump bound of one speed (MODEL.md: rebound if d_max > (5/2)^(2/3) d0);
// dt = +inf when no pair rebounds at v.
Bound jump_bound(const std::vector<PairOf>& pairs, const ContactParams& cp, const TimeStepRule& rule,
                 const ApproachSpeed& s) {
  Bound b{std::numeric_limits<double>::infinity(), {}};
  if (!s.adhesive || cp.chi <= 0 || s.v <= 0) return b;
  for (const auto& q : pairs) {
    const double dmax = hertz_max_overlap(q.kH, q.mstar, s.v);
    if (dmax <= std::pow(2.5, 2.0 / 3.0) * q.d0) continue;  // captured
    const double dt = 2.0 * rule.jump_tolerance * q.mstar * s.v / q.pull;
    if (dt < b.dt)
      b = {dt, fmt::format("the adhesion's jump k_H d0^(3/2) at departure, for a rebound at {:.4g} m/s ({}): "
                           "k_H d0^(3/2) dt / 2 m* <= {} x {:.4g} m/s (time.jump_tolerance)",
                           s.v, s.source, rule.jump_tolerance, s.v)};
  }
  return b;
}

struct Stiffness {
  double dt, period, dref;
  std::string what;
};

Stiffness stiffness_bound(const Particles& p, const ContactParams& cp, double rho, const TimeStepRule& rule,
                          const std::vector<PairOf>& pairs, const std::vector<ApproachSpeed>& speeds) {
  const double amin = *std::min_element(p.radius.begin(), p.radius.end());
  const double d0 = PaperAdhesion::d0(cp.chi, amin, amin);
  const double by_d0 = rule.overlap_factor * d0, by_floor = 0.01 * rule.overlap_floor_percent * 2.0 * amin;
  double dref = std::max(by_d0, by_floor);
  std::string what = by_d0 >= by_floor
                         ? fmt::format("{} x d0 (time.overlap_factor)", rule.overlap_factor)
                         : fmt::format("{}% of the diameter (time.overlap_floor)", rule.overlap_floor_percent);
  for (const auto& s : speeds)
    for (const auto& q : pairs)
      if (const double d = hertz_max_overlap(q.kH, q.mstar, s.v); d > dref) {
        dref = d;
        what = fmt::format("Hertz's d_max at {:.4g} m/s ({})", s.v, s.source);
      }
  const double kH = Hertz::k_H(cp.hertz, amin, amin);
  const double keff = 1.5 * kH * std::sqrt(dref);
  const double m = sphere_mass(rho, amin);
  const double mstar = 0.5 * m;
  const double period = 2.0 * pi * std::sqrt(mstar / keff);
  return {rule.safety * period, period, dref, what};
}
}  // namespace

double required_time_step(const Particles& p, const ContactParams& cp, double rho, const TimeStepRule& rule,
                          const ApproachSpeed& s) {
  if (p.size() == 0) throw std::runtime_error("auto time step: no particles");
  const auto pairs = pairs_of_smallest(p, cp, rho);
  return std::min(stiffness_bound(p, cp, rho, rule, pairs, {s}).dt, jump_bound(pairs, cp, rule, s).dt);
}

TimeStepChoice auto_time_step(const Particles& p, const ContactParams& cp, double rho, const TimeStepRule& rule) {
  if (p.size() == 0) throw std::runtime_error("auto time step: no particles");
  const double amin = *std::min_element(p.radius.begin(), p.radius.end());
  const auto pairs = pairs_of_smallest(p, cp, rho);
  const Stiffness st = stiffness_bound(p, cp, rho, rule, pairs, rule.speeds);
  Bound jump{std::numeric_limits<double>::infinity(), {}};
  for (const auto& s : rule.speeds)
    if (const Bound b = jump_bound(pairs, cp, rule, s); b.dt < jump.dt) jump = b;
  TimeStepChoice c{st.dt, st.period, st.dref, "", ""};
  double vmax = 0.0;
  std::string vsrc = "none";
  for (const auto& s : rule.speeds)
    if (s.v > vmax) vmax = s.v, vsrc = s.source;
  const std::string fastest = fmt::format("fastest approach {:.4g} m/s ({})", vmax, vsrc);
  if (jump.dt < st.dt) {
    c.dt = jump.dt;
    c.bound = jump.what;
    c.reason = fmt::format(
        "dt = {:.4g} s, set by {} ({:.3g} of the period {:.4g} s of two smallest powders, a = {:.4g} "
        "m, at overlap {:.4g} m); {}",
        c.dt, jump.what, c.dt / st.period, st.period, amin, st.dref, fastest);
  } else {
    c.bound = st.what;
    c.reason = fmt::format(
        "dt = {:.4g} s = {} x period {:.4g} s of two smallest powders (a = {:.4g} m) at overlap {:.4g} "
        "m, set by {}; {}",
        c.dt, rule.safety, st.period, amin, st.dref, st.what, fastest);
  }
  return c;
}

}  // namespace crumble
