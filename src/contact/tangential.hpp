#pragma once
// Tangential spring-dashpot with history, eq. (2): f_s = K_s d_s + eta_s dd_s/dt,
// K_s = s K_n, capped at the Coulomb limit; when capped, d_s is rescaled so that the
// spring alone holds the cap (Cundall-Strack).
#include <cmath>
#include <cstdint>

namespace crumble {

enum class FrictionCap : std::uint8_t {
  Magnitude = 0,  // mu |f_n| (MODEL.md default)
  Shifted = 1,    // mu max(0, f_n + k_H d0^(3/2))
};

struct CoulombSpring {
  // Returns f_s and updates ds in place.
  static double force(double& ds, double vt, double Ks, double eta_s, double cap) {
    const double fs = Ks * ds + eta_s * vt;
    if (std::fabs(fs) <= cap) return fs;
    const double fcap = std::copysign(cap, fs);
    ds = Ks > 0.0 ? fcap / Ks : 0.0;
    return fcap;
  }
  static double cap(FrictionCap mode, double mu, double fn, double pull) {
    if (mode == FrictionCap::Magnitude) return mu * std::fabs(fn);
    const double f = fn + pull;
    return mu * (f > 0.0 ? f : 0.0);
  }
};

}  // namespace crumble
