// Contacts inside the boundary layers: found by geometry, periodic wrap included, and
// only within one group.
#include <gtest/gtest.h>

#include "analysis/layer_contacts.hpp"

using namespace crumble;

TEST(AnalysisLayerContacts, SameGroupTouchingPairsOnly) {
  Particles p;
  const double a = 1e-4, rho = 2480;
  // A fixed row across the periodic x edge, a rigid pair, a free powder touching both.
  p.add(0.5e-4, 0, a, 0, 0, 0, Group::Fixed, rho, 10);
  p.add(1.9e-3 - 0.5e-4 + 0.1e-5, 0, a, 0, 0, 0, Group::Fixed, rho, 11);  // touches 10 through the x edge
  p.add(2.49e-4, 0, a, 0, 0, 0, Group::Fixed, rho, 12);                    // touches 10
  p.add(1.0e-3, 5e-4, a, 0, 0, 0, Group::Rigid, rho, 20);
  p.add(1.0e-3 + 1.99e-4, 5e-4, a, 0, 0, 0, Group::Rigid, rho, 21);        // touches 20
  p.add(1.0e-3, 5e-4 - 1.99e-4, a, 0, 0, 0, Group::Free, rho, 30);         // touches 20, other group
  const Box box{0.0, 1.9e-3, -1e-3, 1e-3, false};
  const auto c = layer_contacts(p, box);
  const std::vector<std::pair<std::int64_t, std::int64_t>> want = {{10, 11}, {10, 12}, {20, 21}};
  EXPECT_EQ(c, want);
}
