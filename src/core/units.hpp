#pragma once
// Physical constants and unit helpers. crumble works in SI throughout.
#include <numbers>

namespace crumble {
inline constexpr double pi = std::numbers::pi;

// Mass and moment of inertia of a powder of radius a: a sphere (MODEL.md "Particles").
inline constexpr double sphere_mass(double rho, double a) { return 4.0 / 3.0 * pi * rho * a * a * a; }
inline constexpr double sphere_inertia(double m, double a) { return 0.4 * m * a * a; }
}  // namespace crumble
