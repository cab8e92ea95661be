#pragma once
// Hertz normal elasticity, eq. (3) solved in closed form (MODEL.md "Normal force"):
// F_n = K_n d with K_n = (2/3) E/(1-nu^2) (3 a_i a_j F_n / (2E(a_i+a_j)))^(1/3)
// gives f_el = k_H d^(3/2), k_H = (2/3) E (1-nu^2)^(-3/2) sqrt(R*).
#include <cmath>

#include "contact/lanes.hpp"

namespace crumble {

struct HertzParams {
  double E = 4.9e9;  // Young's modulus [Pa]
  double nu = 0.23;  // Poisson's ratio [-]
};

struct Hertz {
  // The material part of k_H: (2/3) E (1-nu^2)^(-3/2).
  static double material(const HertzParams& p) { return (2.0 / 3.0) * p.E * std::pow(1.0 - p.nu * p.nu, -1.5); }
  // Stiffness prefactor k_H [N/m^1.5] for radii ai, aj, given material(p) (the same bits
  // as k_H(p, ai, aj); loops over pairs compute material(p) once).
  static double k_H(double material, double ai, double aj) {
    const double rstar = ai * aj / (ai + aj);
    return material * std::sqrt(rstar);
  }
  static double k_H(const HertzParams& p, double ai, double aj) { return k_H(material(p), ai, aj); }
  // Wall contact: the wall is a sphere of infinite radius, R* = a.
  static double k_H_wall(const HertzParams& p, double a) { return material(p) * std::sqrt(a); }
  // Elastic force k_H d^(3/2) given sqrt(d). T: double or V8d (contact/lanes.hpp).
  template <class T>
  static T elastic(T kH, T d, T sqrt_d) { return kH * d * sqrt_d; }
  // Secant stiffness K_n = k_H sqrt(d), eq. (3).
  template <class T>
  static T secant(T kH, T sqrt_d) { return kH * sqrt_d; }
};

// Eq. (1) with the repulsive clip: f_in = max(0, f_el + eta_n dd/dt).
struct NormalDamping {
  template <class T>
  static T f_in(T f_el, double eta_n, T ddot) {
    const T f = f_el + eta_n * ddot;
    return select(f > 0.0, f, T(0.0));
  }
};

}  // namespace crumble
