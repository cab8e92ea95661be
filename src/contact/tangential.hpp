#pragma once
// Tangential spring-dashpot with history, eq. (2): f_s = K_s d_s + eta_s dd_s/dt,
// K_s = s K_n, capped at the Coulomb limit; when capped, d_s is rescaled so that the
// spring alone holds the cap (Cundall-Strack).
#include <cmath>
#include <cstdint>

#include "contact/lanes.hpp"

namespace crumble {

enum class FrictionCap : std::uint8_t {
  Magnitude = 0,  // mu |f_n| (MODEL.md default)
  Shifted = 1,    // mu max(0, f_n + k_H d0^(3/2))
  Repulsive = 2,  // mu f_in: the force of eqs. (1) and (3) before the adhesive shift (eq. 2 read literally)
};

struct CoulombSpring {
  // Returns f_s and updates ds in place. T: double or V8d (contact/lanes.hpp). Selects,
  // not branches: the division is evaluated even when nothing is capped (a branch on it
  // mispredicts; at chi = 1 an eighth of the bench's contacts sit at the cap, at random).
  template <class T>
  static T force(T& ds, T vt, T Ks, double eta_s, T cap) {
    const T fs = Ks * ds + eta_s * vt;
    const auto capped = !(lane_abs(fs) <= cap);
    const T fcap = lane_copysign(cap, fs);
    ds = select(capped, select(Ks > 0.0, fcap / Ks, T(0.0)), ds);
    return select(capped, fcap, fs);
  }
  // fin: the clipped repulsive force of eqs. (1), (3); fn: after the adhesion; pull: k_H d0^1.5.
  template <FrictionCap C, class T>
  static T cap_t(double mu, T fin, T fn, T pull) {
    if constexpr (C == FrictionCap::Magnitude) {
      return mu * lane_abs(fn);
    } else if constexpr (C == FrictionCap::Repulsive) {
      return mu * fin;
    } else {
      const T f = fn + pull;
      return mu * select(f > 0.0, f, T(0.0));
    }
  }
  static double cap(FrictionCap mode, double mu, double fin, double fn, double pull) {
    switch (mode) {
      case FrictionCap::Magnitude: return cap_t<FrictionCap::Magnitude>(mu, fin, fn, pull);
      case FrictionCap::Repulsive: return cap_t<FrictionCap::Repulsive>(mu, fin, fn, pull);
      default: return cap_t<FrictionCap::Shifted>(mu, fin, fn, pull);
    }
  }
};

}  // namespace crumble
