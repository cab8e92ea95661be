#pragma once
// The paper's adhesion (section 2, Fig. 1; MODEL.md "Adhesion"): on departure the
// normal force is shifted down by k_H d0^(3/2) so that it vanishes at d = d0 and
// attracts for 0 < d < d0; d0 = (chi/100)(a_i + a_j).
#include <cmath>
#include <cstdint>

#include "contact/lanes.hpp"

namespace crumble {

// Which overlaps count as "departing".
enum class BranchRule : std::uint8_t {
  Velocity = 0,   // dd/dt < 0 (MODEL.md's wording)
  Unloading = 1,  // d below the largest overlap this contact has reached (default: docs/fidelity.md)
};

struct PaperAdhesion {
  static constexpr bool enabled = true;
  static double d0(double chi_percent, double ai, double aj) { return 0.01 * chi_percent * (ai + aj); }
  // Constant subtracted on departure: k_H d0^(3/2).
  static double pull(double kH, double d0) { return kH * d0 * std::sqrt(d0); }
  template <class T, class M>
  static T f_n(T f_in, T pull, M departing) { return select(departing, f_in - pull, f_in); }
};

struct NoAdhesion {
  static constexpr bool enabled = false;
  template <class T, class M>
  static T f_n(T f_in, T, M) { return f_in; }
};

}  // namespace crumble
