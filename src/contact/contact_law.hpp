#pragma once
// The full pair law: Hertz + damping (eqs. 1, 3), the paper's adhesion, tangential
// spring with Coulomb cap (eq. 2). Combined at compile time from the small structs.
#include <cmath>

#include "contact/adhesion.hpp"
#include "contact/hertz.hpp"
#include "contact/tangential.hpp"

namespace crumble {

struct ContactParams {
  HertzParams hertz;
  double chi = 0.0;     // adhesion strength [% of a_i + a_j]
  double eta_n = 0.0;   // normal viscosity [kg/s]
  double eta_s = 0.0;   // tangential viscosity [kg/s]
  double s = 0.41;      // K_s / K_n [-]
  double mu = 0.5;      // friction coefficient [-]
  FrictionCap cap_mode = FrictionCap::Magnitude;
  BranchRule branch = BranchRule::Velocity;
};

// History kept per contact.
struct ContactHistory {
  double ds = 0.0;    // tangential displacement [m]
  double dmax = 0.0;  // largest overlap reached [m]
};

// Relative kinematics of a pair, n pointing from i to j.
struct PairKinematics {
  double d;     // overlap a_i + a_j - R_ij [m]
  double ddot;  // dd/dt, > 0 approaching [m/s]
  double vt;    // tangential velocity of j's contact point relative to i's, along t = z x n [m/s]
};

struct PairForce {
  double fn;  // normal force, > 0 repulsive [N]
  double fs;  // tangential force on i along t [N]
};

template <class Adh>
struct ContactLaw {
  // kH and pull are per-pair constants (see Hertz::k_H, PaperAdhesion::pull).
  static PairForce eval(const ContactParams& p, double kH, double pull, const PairKinematics& k, double dt,
                        ContactHistory& h) {
    const double sd = std::sqrt(k.d);
    const double fin = NormalDamping::f_in(Hertz::elastic(kH, k.d, sd), p.eta_n, k.ddot);
    h.dmax = k.d > h.dmax ? k.d : h.dmax;
    const bool departing = p.branch == BranchRule::Velocity ? k.ddot < 0.0 : k.d < h.dmax;
    const double fn = Adh::f_n(fin, pull, departing);
    h.ds += k.vt * dt;
    const double Ks = p.s * Hertz::secant(kH, sd);
    const double fs = CoulombSpring::force(h.ds, k.vt, Ks, p.eta_s, CoulombSpring::cap(p.cap_mode, p.mu, fn, pull));
    return {fn, fs};
  }
};

}  // namespace crumble
