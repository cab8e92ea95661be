#pragma once
// What relaxation and fracture share (Fig. 2 (2), (3)): the gray layer driven at V_e
// relative to the fixed black layer, free in y under a downward pressure; its velocity
// and pressure steps, at once or ramped (shear.cpp).
#include "protocol/stages/stages.hpp"

namespace crumble {

// Steps at V_e over a shear strain (strain H / (V_e dt), unrounded), and over the strain
// that the stage's key gives.
double shear_steps(const StageContext& x, const StageConfig& sc, double strain);
double strain_steps(const StageContext& x, const StageConfig& sc, const char* key);
// A change of the gray's velocity by V_e takes t_r = ramp_strain H / V_e (0: at once). At
// once, it sends a shear wave of stress rho c dV down the sample, doubled where it meets
// the fixed black layer.
double ramp_steps(const StageContext& x, const StageConfig& sc);
// The gray's pressure goes from the load before the stage to this stage's over
// pressure_ramp of strain at V_e (0: at once, a step that sends a pressure wave down the
// sample, doubled where it meets the fixed black layer: tensile when the load drops).
double pressure_ramp_steps(const StageContext& x, const StageConfig& sc);
void ramp_pressure(StageContext& x, const StageConfig& sc, double from);
// The gray's velocity relative to the black layer, and setting it: the gray alone, or
// (boundary.split_drive) both layers at +-v/2, the black always the gray's negative.
double relative_vx(const StageContext& x);
void drive(StageContext& x, double v);
// The velocity to set this step on the way to target (ramp_strain's slew rate).
double slew(const StageContext& x, const StageConfig& sc, double target);

}  // namespace crumble
