#include "integrate/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/units.hpp"

namespace crumble {

TimeStepChoice auto_time_step(const Particles& p, const ContactParams& cp, double rho, double overlap_factor,
                              double overlap_floor_percent, double safety) {
  if (p.size() == 0) throw std::runtime_error("auto time step: no particles");
  const double amin = *std::min_element(p.radius.begin(), p.radius.end());
  const double d0 = PaperAdhesion::d0(cp.chi, amin, amin);
  const double dref = std::max(overlap_factor * d0, 0.01 * overlap_floor_percent * 2.0 * amin);
  const double kH = Hertz::k_H(cp.hertz, amin, amin);
  const double keff = 1.5 * kH * std::sqrt(dref);
  const double m = sphere_mass(rho, amin);
  const double mstar = 0.5 * m;
  const double period = 2.0 * pi * std::sqrt(mstar / keff);
  TimeStepChoice c{safety * period, period, dref, {}};
  c.reason = fmt::format(
      "dt = {:.4g} s = {} x period {:.4g} s of two smallest powders (a = {:.4g} m) at overlap {:.4g} m "
      "(max of {} x d0 and {}% of the diameter)",
      c.dt, safety, period, amin, dref, overlap_factor, overlap_floor_percent);
  return c;
}

}  // namespace crumble
