#pragma once
// A flat horizontal wall, frictionless, Hertz (R* = a) plus eta_n damping, no adhesion.
// A movable wall has a mass and is pushed by a pressure (force = pressure * box width).
#include <cstdint>
#include <vector>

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

// A box closed in y: a fixed bottom wall at ylo and a fixed top wall at yhi.
inline std::vector<FlatWall> closing_walls(double ylo, double yhi) {
  FlatWall lo, hi;
  lo.y = ylo;
  lo.top = false;
  hi.y = yhi;
  hi.top = true;
  return {lo, hi};
}

}  // namespace crumble
