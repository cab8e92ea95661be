// Engine::set_contact: a change of chi alone keeps k_H and gives every pair the pull of the
// new chi (the settle's ramp calls it every step); a new material recomputes k_H.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/adhesion.hpp"
#include "contact/hertz.hpp"
#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
void expect_constants(const Engine& e, const ContactParams& c) {
  const ContactList& cl = e.contacts();
  ASSERT_GT(cl.size(), 100u);
  for (std::size_t k = 0; k < cl.size(); ++k) {
    const double ai = e.p.radius[cl.i[k]], aj = e.p.radius[cl.j[k]];
    const double kh = Hertz::k_H(c.hertz, ai, aj);
    ASSERT_EQ(cl.kh[k], kh) << "pair " << k;
    ASSERT_EQ(cl.pull[k], c.chi > 0.0 ? PaperAdhesion::pull(kh, PaperAdhesion::d0(c.chi, ai, aj)) : 0.0)
        << "pair " << k;
  }
}
}  // namespace

TEST(SetContact, ChiAloneGivesThePullsOfTheNewChiAndANewMaterialNewStiffnesses) {
  Engine e;
  run_adhesive_packing(e, 12, 12, 50);
  expect_constants(e, e.cp);
  ContactParams c = e.cp;
  for (const double chi : {0.0, 0.37, 3.0}) {
    c.chi = chi;
    e.set_contact(c);
    SCOPED_TRACE("chi " + std::to_string(chi));
    expect_constants(e, c);
  }
  c.hertz.E *= 2.0;  // stiffer: every k_H doubles
  const double kh0 = e.contacts().kh[0];
  e.set_contact(c);
  expect_constants(e, c);
  EXPECT_NEAR(e.contacts().kh[0], 2.0 * kh0, 1e-12 * kh0);
  c.hertz.nu = 0.3;
  e.set_contact(c);
  expect_constants(e, c);
}
