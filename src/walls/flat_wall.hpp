#pragma once
// A flat horizontal wall, frictionless, Hertz (R* = a) plus eta_n damping, no adhesion.
// A movable wall has a mass and is pushed by a pressure (force = pressure * box width).
#include <cstdint>

namespace crumble {

struct FlatWall {
  double y = 0.0;          // position [m]
  double vy = 0.0;         // velocity [m/s]
  bool top = true;         // true: particles below it; false: particles above it
  bool movable = false;    // false: fixed in place
  double mass = 0.0;       // [kg], movable walls only
  double pressure = 0.0;   // pushing into the sample [N/m]
  double vmax = 0.0;       // speed limit [m/s], 0 = none
  double contact_force = 0.0;  // last force of the particles on the wall, + pushes it outward [N]
  std::uint32_t contacts = 0;  // last number of touching particles
};

}  // namespace crumble
