// The pair law against its closed form (MODEL.md eqs. 1-3 and adhesion), both branches.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact_law.hpp"

using namespace crumble;

namespace {
const HertzParams hp{4.9e9, 0.23};
ContactParams params(double chi) {
  ContactParams p;
  p.hertz = hp;
  p.chi = chi;
  p.eta_n = 8e-5;
  p.eta_s = 5e-5;
  p.mu = 0.5;
  return p;
}
}  // namespace

TEST(ContactLaw, HertzPrefactorClosedForm) {
  // k_H = (2/3) E (1-nu^2)^(-3/2) sqrt(R*) for a = 1e-4 and 0.5e-4.
  const double rstar = 1e-4 * 0.5e-4 / 1.5e-4;
  const double expect = 2.0 / 3.0 * 4.9e9 / std::pow(1 - 0.23 * 0.23, 1.5) * std::sqrt(rstar);
  EXPECT_NEAR(Hertz::k_H(hp, 1e-4, 0.5e-4), expect, 1e-12 * expect);
  // Eq. (3) read literally: K_n = (2/3) E/(1-nu^2) (3 a_i a_j F / (2 E (a_i+a_j)))^(1/3) with F = K_n d.
  const double d = 1.3e-6, kH = Hertz::k_H(hp, 1e-4, 0.5e-4);
  const double F = kH * std::pow(d, 1.5);
  const double Kn_eq3 = 2.0 / 3.0 * 4.9e9 / (1 - 0.23 * 0.23) * std::cbrt(3.0 * rstar * F / (2.0 * 4.9e9));
  EXPECT_NEAR(F / d, Kn_eq3, 1e-9 * Kn_eq3);
}

TEST(ContactLaw, ApproachingBranchIsHertzPlusDamping) {
  const auto p = params(2.0);
  const double kH = Hertz::k_H(hp, 1e-4, 1e-4);
  const double pull = PaperAdhesion::pull(kH, PaperAdhesion::d0(2.0, 1e-4, 1e-4));
  for (double d : {1e-7, 1e-6, 5e-6}) {
    ContactHistory h;
    const auto f = ContactLaw<PaperAdhesion>::eval(p, kH, pull, {d, 0.01, 0.0}, 1e-8, h);
    const double expect = kH * std::pow(d, 1.5) + 8e-5 * 0.01;
    EXPECT_NEAR(f.fn, expect, 1e-12 * expect) << "d = " << d;
  }
}

TEST(ContactLaw, DepartingBranchIsShiftedByPullOff) {
  const auto p = params(2.0);
  const double a = 1e-4, kH = Hertz::k_H(hp, a, a);
  const double d0 = 0.02 * 2 * a;
  const double pull = PaperAdhesion::pull(kH, d0);
  EXPECT_NEAR(pull, kH * std::pow(d0, 1.5), 1e-12 * pull);
  for (double d : {1e-7, 2e-6, d0, 8e-6}) {
    ContactHistory h;
    const double ddot = -0.01;
    const auto f = ContactLaw<PaperAdhesion>::eval(p, kH, pull, {d, ddot, 0.0}, 1e-8, h);
    const double fin = std::max(0.0, kH * std::pow(d, 1.5) + 8e-5 * ddot);
    EXPECT_NEAR(f.fn, fin - pull, 1e-9 * pull) << "d = " << d;
  }
  // Without damping the departing force vanishes at d = d0 and attracts below it.
  auto p0 = p;
  p0.eta_n = 0;
  ContactHistory h;
  EXPECT_NEAR(ContactLaw<PaperAdhesion>::eval(p0, kH, pull, {d0, -1.0, 0.0}, 1e-8, h).fn, 0.0, 1e-12 * pull);
  EXPECT_LT(ContactLaw<PaperAdhesion>::eval(p0, kH, pull, {0.5 * d0, -1.0, 0.0}, 1e-8, h).fn, 0.0);
  // Damping never pulls: a fast departure clips f_in at zero, leaving exactly -pull.
  EXPECT_DOUBLE_EQ(ContactLaw<PaperAdhesion>::eval(p, kH, pull, {1e-7, -100.0, 0.0}, 1e-8, h).fn, -pull);
  EXPECT_DOUBLE_EQ(ContactLaw<NoAdhesion>::eval(p, kH, 0.0, {1e-7, -100.0, 0.0}, 1e-8, h).fn, 0.0);
}

TEST(ContactLaw, UnloadingBranchRule) {
  auto p = params(2.0);
  p.branch = BranchRule::Unloading;
  p.eta_n = 0;
  const double kH = Hertz::k_H(hp, 1e-4, 1e-4), pull = 1e-3;
  ContactHistory h;
  // Loading to 3e-6: repulsive Hertz even if the rate is negative for a moment.
  EXPECT_NEAR(ContactLaw<PaperAdhesion>::eval(p, kH, pull, {3e-6, -1.0, 0}, 1e-8, h).fn, kH * std::pow(3e-6, 1.5), 1e-15);
  EXPECT_DOUBLE_EQ(h.dmax, 3e-6);
  // Below the largest overlap: shifted, whatever the rate.
  EXPECT_NEAR(ContactLaw<PaperAdhesion>::eval(p, kH, pull, {2e-6, +1.0, 0}, 1e-8, h).fn, kH * std::pow(2e-6, 1.5) - pull,
              1e-15);
}

TEST(ContactLaw, TangentialBelowCapIsSpringDashpot) {
  const auto p = params(0.0);
  const double kH = Hertz::k_H(hp, 1e-4, 1e-4), d = 2e-6, dt = 1e-8, vt = 0.01;
  ContactHistory h{1e-7, 0};
  const auto f = ContactLaw<NoAdhesion>::eval(p, kH, 0, {d, 0.0, vt}, dt, h);
  const double ds = 1e-7 + vt * dt;
  const double Ks = 0.41 * kH * std::sqrt(d);
  EXPECT_DOUBLE_EQ(h.ds, ds);
  EXPECT_NEAR(f.fs, Ks * ds + 5e-5 * vt, 1e-12 * std::fabs(f.fs));
  EXPECT_LT(std::fabs(f.fs), 0.5 * f.fn);
}

TEST(ContactLaw, TangentialCappedAndRescaled) {
  const auto p = params(0.0);
  const double kH = Hertz::k_H(hp, 1e-4, 1e-4), d = 2e-6;
  ContactHistory h{-1e-5, 0};  // far past the stick limit mu d / s = 2.4e-6
  const auto f = ContactLaw<NoAdhesion>::eval(p, kH, 0, {d, 0.0, 0.0}, 1e-8, h);
  const double fn = kH * std::pow(d, 1.5);
  EXPECT_NEAR(f.fs, -0.5 * fn, 1e-12 * fn);
  EXPECT_NEAR(h.ds, -0.5 * fn / (0.41 * kH * std::sqrt(d)), 1e-18);  // spring alone holds the cap
}

TEST(ContactLaw, ShiftedCapUsesPullOff) {
  auto p = params(2.0);
  p.cap_mode = FrictionCap::Shifted;
  p.eta_n = 0;
  const double kH = Hertz::k_H(hp, 1e-4, 1e-4), pull = PaperAdhesion::pull(kH, 4e-6), d = 1e-6;
  ContactHistory h{1e-4, 0};
  const auto f = ContactLaw<PaperAdhesion>::eval(p, kH, pull, {d, -1.0, 0.0}, 1e-8, h);
  EXPECT_LT(f.fn, 0.0);
  EXPECT_NEAR(f.fs, 0.5 * (f.fn + pull), 1e-12 * pull);
  // Magnitude cap on the same state: mu |f_n|.
  p.cap_mode = FrictionCap::Magnitude;
  ContactHistory h2{1e-4, 0};
  const auto g = ContactLaw<PaperAdhesion>::eval(p, kH, pull, {d, -1.0, 0.0}, 1e-8, h2);
  EXPECT_NEAR(g.fs, 0.5 * std::fabs(g.fn), 1e-12 * pull);
}

TEST(ContactLaw, RepulsiveCapUsesForceBeforeAdhesion) {
  // Eq. (2) read literally: cap = mu f_in, f_in = max(0, k_H d^1.5 + eta_n dd/dt) of eqs. (1), (3).
  auto p = params(2.0);
  p.cap_mode = FrictionCap::Repulsive;
  const double kH = Hertz::k_H(hp, 1e-4, 1e-4), pull = PaperAdhesion::pull(kH, 4e-6), d = 1e-6, ddot = -0.01;
  ContactHistory h{1e-4, 0};  // far past the stick limit
  const auto f = ContactLaw<PaperAdhesion>::eval(p, kH, pull, {d, ddot, 0.0}, 1e-8, h);
  const double fin = kH * std::pow(d, 1.5) + 8e-5 * ddot;
  ASSERT_GT(fin, 0.0);
  EXPECT_NEAR(f.fn, fin - pull, 1e-12 * pull);  // departing: shifted, attractive here
  EXPECT_LT(f.fn, 0.0);
  EXPECT_NEAR(f.fs, 0.5 * fin, 1e-12 * fin);
  EXPECT_NEAR(h.ds, 0.5 * fin / (0.41 * kH * std::sqrt(d)), 1e-12 * h.ds);
  // Departing so fast that the damping makes f_in negative: clipped to 0, so no friction.
  ContactHistory h2{1e-4, 0};
  const double fast = -2.0 * kH * std::pow(d, 1.5) / 8e-5;
  const auto g = ContactLaw<PaperAdhesion>::eval(p, kH, pull, {d, fast, 0.0}, 1e-8, h2);
  EXPECT_NEAR(g.fn, -pull, 1e-12 * pull);
  EXPECT_EQ(g.fs, 0.0);
  // Under the magnitude cap the same departing state holds mu |f_in - pull|, a different value.
  p.cap_mode = FrictionCap::Magnitude;
  ContactHistory h3{1e-4, 0};
  const auto m = ContactLaw<PaperAdhesion>::eval(p, kH, pull, {d, ddot, 0.0}, 1e-8, h3);
  EXPECT_NEAR(m.fs, 0.5 * std::fabs(fin - pull), 1e-12 * pull);
  EXPECT_GT(std::fabs(m.fs - f.fs), 1e-3 * fin);
}
