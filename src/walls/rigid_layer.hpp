#pragma once
// The gray layer: all Group::Rigid powders move as one body. Horizontal velocity is
// prescribed; vertical motion is free under the contact forces and a downward pressure
// (force = pressure * box width). Rotation locked.

namespace crumble {

struct RigidLayer {
  double vx = 0.0;          // prescribed horizontal velocity [m/s]
  double vy = 0.0;          // vertical velocity of the body [m/s]
  double pressure = 0.0;    // downward [N/m]
  double mass = 0.0;        // sum of member masses [kg], set by Engine::init
  double x_disp = 0.0;      // horizontal displacement since reset [m]
  double y_disp = 0.0;      // vertical displacement since reset [m]
  double fx = 0.0, fy = 0.0;  // last contact force on the body [N]
  bool free_y = true;       // false: vertical motion locked too
};

}  // namespace crumble
