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
  double dmax = 0.0;  // largest overlap reached [m]; tracked under BranchRule::Unloading only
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

// The scalar constants of the law, loaded once outside a pair loop.
struct LawConstants {
  double eta_n, eta_s, s, mu;
  explicit LawConstants(const ContactParams& p) : eta_n(p.eta_n), eta_s(p.eta_s), s(p.s), mu(p.mu) {}
};

// Calls f.template operator()<B, C>() with the branch rule and cap of p fixed at compile time.
template <class F>
decltype(auto) dispatch_law(const ContactParams& p, F&& f) {
  auto cap = [&]<BranchRule B>() -> decltype(auto) {
    switch (p.cap_mode) {
      case FrictionCap::Magnitude: return f.template operator()<B, FrictionCap::Magnitude>();
      case FrictionCap::Repulsive: return f.template operator()<B, FrictionCap::Repulsive>();
      default: return f.template operator()<B, FrictionCap::Shifted>();
    }
  };
  return p.branch == BranchRule::Velocity ? cap.template operator()<BranchRule::Velocity>()
                                          : cap.template operator()<BranchRule::Unloading>();
}

template <class Adh>
struct ContactLaw {
  // The law with the branch rule and the friction cap fixed at compile time (what the
  // pair loop uses: no run-time branch left). kH and pull are per-pair constants (see
  // Hertz::k_H, PaperAdhesion::pull); sd = sqrt(d), computed by the caller (the pair
  // loop computes it with the geometry). T: double, or V8d for 8 pairs at once
  // (contact/lanes.hpp); ds and dmax are updated in place, fn and fs are outputs.
  //
  // dt = 0 evaluates the force from the stored tangential displacement without
  // advancing it (the kernels' initial force pass).
  //
  // dmax is read and updated only under BranchRule::Unloading; under Velocity it is
  // passed through as it is.
  template <BranchRule B, FrictionCap C, class T>
  static void eval_v(const LawConstants& p, T kH, T pull, T d, T sd, T ddot, T vt, double dt, T& ds, T& dmax,
                     T& fn, T& fs) {
    const T fin = NormalDamping::f_in(Hertz::elastic(kH, d, sd), p.eta_n, ddot);
    auto departing = ddot < 0.0;
    if constexpr (B == BranchRule::Unloading) {
      dmax = select(d > dmax, d, dmax);
      departing = d < dmax;
    }
    fn = Adh::f_n(fin, pull, departing);
    ds = ds + vt * dt;
    const T Ks = p.s * Hertz::secant(kH, sd);
    fs = CoulombSpring::force(ds, vt, Ks, p.eta_s, CoulombSpring::cap_t<C>(p.mu, fin, fn, pull));
  }

  template <BranchRule B, FrictionCap C>
  static PairForce eval_t(const LawConstants& p, double kH, double pull, const PairKinematics& k, double dt,
                          ContactHistory& h) {
    PairForce f;
    eval_v<B, C>(p, kH, pull, k.d, std::sqrt(k.d), k.ddot, k.vt, dt, h.ds, h.dmax, f.fn, f.fs);
    return f;
  }

  // Run-time choice of the branch rule and cap (tests, reference kernel).
  static PairForce eval(const ContactParams& p, double kH, double pull, const PairKinematics& k, double dt,
                        ContactHistory& h) {
    const LawConstants c(p);
    return dispatch_law(p, [&]<BranchRule B, FrictionCap C>() { return eval_t<B, C>(c, kH, pull, k, dt, h); });
  }
};

}  // namespace crumble
