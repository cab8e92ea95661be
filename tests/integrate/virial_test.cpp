// The contact virial W = sum over pairs of l (x) F (the isotropic compression's P_xx):
// exact for one pair across the periodic edge, and the same from the fast and the
// reference kernel on a dense packing (tests/protocol/compress_test.cpp: it equals the
// wall load in a packing at rest).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "contact/hertz.hpp"
#include "core/reduce.hpp"
#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
// Two powders at rest overlapping by d along the direction (cos t, sin t), the pair
// straddling the periodic x edge (powder 1 sits left of powder 0 in box coordinates).
Engine tilted_pair(KernelKind k, double a1, double a2, double d, double t) {
  Engine e;
  const double r = a1 + a2 - d;
  const double L = 2e-3;
  e.p.add(0.5 * L - 0.2 * r * std::cos(t), 0.0, a1, 0, 0, 0, Group::Free, rho, 0);
  e.p.add(-0.5 * L + 0.8 * r * std::cos(t), r * std::sin(t), a2, 0, 0, 0, Group::Free, rho, 1);
  e.box = Box{-0.5 * L, 0.5 * L, -1e-3, 1e-3, true};
  e.cp = paper_contact(0.0, 0.3, 0.3);  // no adhesion; damping is idle at rest
  e.set.dt = 1e-9;
  e.set.skin = 2e-5;
  e.set.kernel = k;
  e.init();
  return e;
}
}  // namespace

TEST(Virial, OnePairIsTheBranchVectorTimesTheHertzForce) {
  const double a1 = 1e-4, a2 = 0.7e-4, d = 2e-7, t = 0.6;
  const double r = a1 + a2 - d;
  const double f = Hertz::elastic(Hertz::k_H(paper_contact(0, 0, 0).hertz, a1, a2), d, std::sqrt(d));
  const double c = std::cos(t), s = std::sin(t);
  for (const KernelKind k : {KernelKind::Fast, KernelKind::Reference}) {
    const Engine e = tilted_pair(k, a1, a2, d, t);
    ASSERT_EQ(e.touching, 1u);
    const auto w = e.contact_virial();
    // Repulsion: the force on powder 1 points along l, so W is positive definite.
    EXPECT_NEAR(w[0], f * r * c * c, 1e-9 * f * r);
    EXPECT_NEAR(w[1], f * r * s * s, 1e-9 * f * r);
    EXPECT_NEAR(w[2], f * r * c * s, 1e-9 * f * r);
  }
}

TEST(Virial, FastAndReferenceKernelsAgreeOnADensePacking) {
  Engine fast, ref;
  random_packing(fast, 12, 12, 1e-4, 0.05, 0.05, 7, true, 2.0, 0.02);
  random_packing(ref, 12, 12, 1e-4, 0.05, 0.05, 7, true, 2.0, 0.02);
  fast.cp = ref.cp = paper_contact(2.0, 0.3, 0.3);
  fast.set.dt = ref.set.dt = 2e-9;
  fast.set.skin = ref.set.skin = 2e-5;
  ref.set.kernel = KernelKind::Reference;
  fast.init();
  ref.init();
  fast.run(200);  // contacts with history, adhesion and friction
  ref.run(200);
  ASSERT_GT(fast.touching, 50u);
  ASSERT_EQ(fast.touching, ref.touching);
  const auto a = fast.contact_virial(), b = ref.contact_virial();
  const double scale = std::fabs(a[0]) + std::fabs(a[1]);
  for (int m = 0; m < 3; ++m) EXPECT_NEAR(a[m], b[m], 1e-9 * scale) << m;
}

TEST(Virial, BranchFreeSumEqualsTheSumOverTouchingPairsBitForBit) {
  Engine e;
  run_adhesive_packing(e, 60, 60, 200);
  const ContactList& cl = e.contacts();
  ASSERT_GT(e.touching, 50u);
  ASSERT_LT(e.touching, cl.size()) << "the list must hold pairs that do not touch";
  ASSERT_GT(cl.size(), 2 * reduce_block) << "more than one block of the sum";
  // The sum written out: touching pairs only, in pair order, in the blocks of the sum.
  std::array<double, 3> want{};
  std::vector<std::array<double, 3>> part((cl.size() + reduce_block - 1) / reduce_block);
  for (std::size_t k = 0; k < cl.size(); ++k) {
    if (!cl.touching[k]) continue;
    const std::size_t a = cl.i[k], b = cl.j[k];
    const double dx = e.p.x[b] + cl.imx[k] * e.box.lx() - e.p.x[a];
    const double dy = e.p.y[b] + cl.imy[k] * e.box.ly() - e.p.y[a];
    auto& acc = part[k / reduce_block];
    acc[0] -= dx * cl.fx[k];
    acc[1] -= dy * cl.fy[k];
    acc[2] -= dx * cl.fy[k];
  }
  for (const auto& acc : part)
    for (int m = 0; m < 3; ++m) want[m] += acc[m];
  const auto got = e.contact_virial();
  for (int m = 0; m < 3; ++m) EXPECT_EQ(got[m], want[m]) << m;
}
