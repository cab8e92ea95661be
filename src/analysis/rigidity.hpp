#pragma once
// Rigidity of the packing (beyond the paper; issue 24): the shear modulus from the
// initial slope of shear stress against strain, and the coordination against the
// isostatic value with the rattlers' share.
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace crumble {

// The isostatic coordination of discs in 2D: 2 d = 4 without friction, d + 1 = 3 with
// it (a frictional contact carries a tangential force too, so fewer contacts fix the
// degrees of freedom, rotations included).
inline double isostatic_coordination(bool frictional) { return frictional ? 3.0 : 4.0; }

struct CoordinationResult {
  std::size_t powders = 0;  // included powders
  double isostatic = 0;     // z_iso
  double mean = 0;          // mean contacts of the included powders
  double backbone = 0;      // ... of those that are no rattlers
  double excess = 0;        // backbone - isostatic
  double rattler_fraction = 0;
};

// Contacts counted per powder over the pairs (every pair counts for both powders);
// statistics over the included powders; a rattler has fewer than rattler_contacts.
// NaN throughout when none is included (backbone and excess: when all are rattlers).
CoordinationResult coordination_statistics(std::size_t n,
                                           std::span<const std::pair<std::uint32_t, std::uint32_t>> contacts,
                                           std::span<const std::uint8_t> include, bool frictional,
                                           int rattler_contacts);

struct ModulusFit {
  double modulus = 0;  // slope of stress against strain
  double r2 = 0;
  std::size_t points = 0;
};

// The least-squares slope of points added one at a time (a live stage adds one a step,
// so it keeps five sums, not the series). NaN with fewer than three points or one strain.
struct SlopeSums {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  void add(double x, double y) { n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y; }
  double slope() const;
};

// The initial slope of a stress-strain series: the least-squares line through the points
// from the first one while the strain stays within `window` of its first value (the
// series' first monotone stretch). NaN with fewer than three such points.
ModulusFit initial_modulus(std::span<const double> strain, std::span<const double> stress, double window);

}  // namespace crumble
