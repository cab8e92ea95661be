// What relaxation and fracture share: the start of a shear stage, and the gray layer's
// drive (shear.hpp).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "protocol/stages/shear.hpp"

namespace crumble {

double begin_shear(StageContext& x, const StageConfig& sc) {
  // The load on the top before: the gray's pressure, or the compression's top wall.
  const double before = x.st.layers ? x.e.rigid.pressure
                                    : (x.e.walls.empty() ? sc.real("pressure") : x.e.walls.back().pressure);
  if (!x.st.layers) {
    // The formed network, unless the compression's settle took it when adhesion came on.
    if (x.st.formed.empty()) x.st.formed = x.e.touching_pairs();
    x.pick_layers();
  }
  x.st.height = x.sample_height();
  x.st.x0 = x.e.rigid.x_disp;
  x.e.rigid.pressure = sc.real("pressure");
  x.e.rigid.free_y = !sc.flag("hold_height");
  if (!x.e.rigid.free_y) {
    x.e.rigid.vy = 0.0;
    x.log.info("stage {}: the gray layer held at its height (hold_height)", sc.type);
  }
  return before;
}

double shear_steps(const StageContext& x, const StageConfig& sc, double strain) {
  return strain * x.st.height / (sc.real("velocity") * x.e.set.dt);
}
double strain_steps(const StageContext& x, const StageConfig& sc, const char* key) {
  return shear_steps(x, sc, sc.real(key));
}
double ramp_steps(const StageContext& x, const StageConfig& sc) { return strain_steps(x, sc, "ramp_strain"); }
double pressure_ramp_steps(const StageContext& x, const StageConfig& sc) {
  return strain_steps(x, sc, "pressure_ramp");
}
void ramp_pressure(StageContext& x, const StageConfig& sc, double from) {
  const double P = sc.real("pressure");
  const double n = pressure_ramp_steps(x, sc);
  if (n <= 0) return;
  x.e.rigid.pressure = from + (P - from) * std::min(1.0, static_cast<double>(x.st.stage_step) / n);
}
double relative_vx(const StageContext& x) {
  return x.ps.flag("boundary.split_drive") ? 2.0 * x.e.rigid.vx : x.e.rigid.vx;
}
void drive(StageContext& x, double v) {
  const bool split = x.ps.flag("boundary.split_drive");
  x.e.rigid.vx = split ? 0.5 * v : v;
  x.e.fixed_vx = split ? -0.5 * v : 0.0;
}
double slew(const StageContext& x, const StageConfig& sc, double target) {
  const double n = ramp_steps(x, sc);
  if (n <= 0) return target;
  const double dv = sc.real("velocity") / n, v = relative_vx(x);
  return std::clamp(target, v - dv, v + dv);
}

}  // namespace crumble
