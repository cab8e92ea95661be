#pragma once
// Automatic time step from the stiffest contact the run can reach.
#include <string>

#include "contact/contact_law.hpp"
#include "core/particles.hpp"

namespace crumble {

struct TimeStepChoice {
  double dt;            // chosen step [s]
  double period;        // 2 pi sqrt(m*/k_eff) of the stiffest, lightest pair [s]
  double overlap;       // overlap assumed for k_eff [m]
  std::string reason;   // one line for the log
};

// Stiffest pair: the smallest powder against itself at the largest expected overlap
// d_ref = max(overlap_factor * d0, overlap_floor_percent/100 * 2 a_min); the tangent
// stiffness of Hertz there is 1.5 k_H sqrt(d_ref). dt = safety * period.
TimeStepChoice auto_time_step(const Particles& p, const ContactParams& cp, double rho, double overlap_factor,
                              double overlap_floor_percent, double safety);

}  // namespace crumble
