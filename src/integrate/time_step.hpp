#pragma once
// Automatic time step from the stiffest contact the run can reach, and the fastest.
#include <string>
#include <vector>

#include "contact/contact_law.hpp"
#include "core/particles.hpp"

namespace crumble {

// A relative speed at which two powders (or a powder and a wall) can meet.
struct ApproachSpeed {
  double v = 0.0;         // [m/s]
  bool adhesive = false;  // the contact law then has the paper's adhesion (chi > 0)
  std::string source;     // for the log, e.g. "2 x stage.compress.wall_vmax"
};

struct TimeStepRule {
  double overlap_factor = 2.0;         // time.overlap_factor: expected overlap in units of d0
  double overlap_floor_percent = 1.0;  // time.overlap_floor: ... at least this % of the diameter
  double safety = 0.04;                // time.safety: dt = safety x period
  double jump_tolerance = 0.002;       // time.jump_tolerance: see auto_time_step
  std::vector<ApproachSpeed> speeds;   // the fastest approaches the inputs allow
};

struct TimeStepChoice {
  double dt;            // chosen step [s]
  double period;        // 2 pi sqrt(m*/k_eff) of the stiffest, lightest pair [s]
  double overlap;       // overlap assumed for k_eff [m]
  std::string bound;    // the bound that set dt, for the log
  std::string reason;   // one line for the log
};

// Hertz's largest overlap of a head-on approach at relative speed v, undamped:
// (1/2) m* v^2 = (2/5) k_H d_max^(5/2) (eqs. 1, 3).
double hertz_max_overlap(double kH, double mstar, double v);

// Two bounds, the smaller wins:
// - stiffness: safety x the period 2 pi sqrt(m*/k_eff) of the smallest powder against
//   itself, k_eff = 1.5 k_H sqrt(d_ref) (Hertz's tangent stiffness), at the largest
//   expected overlap d_ref = max(overlap_factor d0, overlap_floor_percent/100 2 a_min,
//   d_max(v) of every speed, over the pairs the smallest powder forms);
// - adhesion jump: the departing force drops by k_H d0^(3/2) at once (section 2); velocity
//   Verlet switches branches at a whole step, so a rebound's speed is off by up to
//   k_H d0^(3/2) dt / (2 m*). For every adhesive speed v at which such a pair rebounds
//   (d_max > (5/2)^(2/3) d0), dt <= 2 jump_tolerance m* v / (k_H d0^(3/2)). Captured
//   contacts (the paper's gentle runs) are not bound by it.
TimeStepChoice auto_time_step(const Particles& p, const ContactParams& cp, double rho, const TimeStepRule& rule);

// The step the rule requires for one approach speed alone (and the rest overlap).
double required_time_step(const Particles& p, const ContactParams& cp, double rho, const TimeStepRule& rule,
                          const ApproachSpeed& s);

}  // namespace crumble
