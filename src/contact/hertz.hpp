#pragma once
// Hertz normal elasticity, eq. (3) solved in closed form (MODEL.md "Normal force"):
// F_n = K_n d with K_n = (2/3) E/(1-nu^2) (3 a_i a_j F_n / (2E(a_i+a_j)))^(1/3)
// gives f_el = k_H d^(3/2), k_H = (2/3) E (1-nu^2)^(-3/2) sqrt(R*).
#include <cmath>

namespace crumble {

struct HertzParams {
  double E = 4.9e9;  // Young's modulus [Pa]
  double nu = 0.23;  // Poisson's ratio [-]
};

struct Hertz {
  // Stiffness prefactor k_H [N/m^1.5] for radii ai, aj.
  static double k_H(const HertzParams& p, double ai, double aj) {
    const double rstar = ai * aj / (ai + aj);
    return (2.0 / 3.0) * p.E * std::pow(1.0 - p.nu * p.nu, -1.5) * std::sqrt(rstar);
  }
  // Wall contact: the wall is a sphere of infinite radius, R* = a.
  static double k_H_wall(const HertzParams& p, double a) {
    return (2.0 / 3.0) * p.E * std::pow(1.0 - p.nu * p.nu, -1.5) * std::sqrt(a);
  }
  // Elastic force k_H d^(3/2) given sqrt(d).
  static double elastic(double kH, double d, double sqrt_d) { return kH * d * sqrt_d; }
  // Secant stiffness K_n = k_H sqrt(d), eq. (3).
  static double secant(double kH, double sqrt_d) { return kH * sqrt_d; }
};

// Eq. (1) with the repulsive clip: f_in = max(0, f_el + eta_n dd/dt).
struct NormalDamping {
  static double f_in(double f_el, double eta_n, double ddot) {
    const double f = f_el + eta_n * ddot;
    return f > 0.0 ? f : 0.0;
  }
};

}  // namespace crumble
