// Engine::step(true), which takes the next step's first half kick and drift of the free
// powders inside the force pass, against step(false): the same bits after every step,
// with walls, the gray layer, rebuilds and re-sorts, on every lane set.
#include <gtest/gtest.h>

#include <string>

#include "contact/pair_block.hpp"
#include "support/lane_guard.hpp"
#include "protocol/bench_system.hpp"
#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
void setup(Engine& e) {
  random_packing(e, 14, 12, 1e-4, 0.03, 0.3, 11, false, 1.99, 0.01);
  e.cp = paper_contact(2.0, 8e-5, 5e-5);
  e.set.dt = 1e-8;
  e.set.skin = 1e-6;  // rebuilds (and re-sorts) every few dozen steps
  e.walls = {FlatWall{0.0, 0, false}, FlatWall{e.box.yhi, 0, true}};
  e.init();
}

// The first field of the first powder where a and b differ ("" if none).
std::string first_difference(const Engine& a, const Engine& b) {
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    const std::pair<const char*, bool> f[] = {
        {"id", a.p.id[i] == b.p.id[i]},   {"x", a.p.x[i] == b.p.x[i]},     {"y", a.p.y[i] == b.p.y[i]},
        {"vx", a.p.vx[i] == b.p.vx[i]},   {"vy", a.p.vy[i] == b.p.vy[i]},  {"omega", a.p.omega[i] == b.p.omega[i]},
        {"fx", a.p.fx[i] == b.p.fx[i]},   {"fy", a.p.fy[i] == b.p.fy[i]},  {"torque", a.p.torque[i] == b.p.torque[i]}};
    for (const auto& [name, same] : f)
      if (!same) return std::string(name) + " of powder " + std::to_string(i);
  }
  return "";
}
}  // namespace

TEST(LookAhead, TheSameBitsAsTheStepWithoutIt) {
  LaneGuard guard;
  for (const LaneSet s : available_lane_sets()) {
    set_lane_set(s);
    SCOPED_TRACE("lanes " + lane_set_name(s));
    Engine plain, ahead;
    setup(plain);
    setup(ahead);
    for (int k = 0; k < 400; ++k) {
      plain.step(false);
      ahead.step(true);
      const std::string d = first_difference(plain, ahead);
      ASSERT_EQ(d, "") << "after step " << k + 1;
    }
    EXPECT_GT(ahead.rebuilds, 3);
    EXPECT_EQ(plain.rebuilds, ahead.rebuilds);
  }
}

// The sheared packing of `crumble bench --system packing`: the black layer fixed, the gray
// layer driven and free in y under its pressure (its powders are kicked after the pass),
// list rebuilds as it shears.
TEST(LookAhead, TheSameBitsWithTheLayersOfTheShear) {
  LaneGuard guard;
  for (const LaneSet s : available_lane_sets()) {
    set_lane_set(s);
    SCOPED_TRACE("lanes " + lane_set_name(s));
    Engine plain, ahead;
    PackingSpec spec;
    spec.per_row = 24;
    spec.rows = 24;
    make_packing_system(plain, spec);
    make_packing_system(ahead, spec);
    for (int k = 0; k < 3000; ++k) {
      plain.step(false);
      ahead.step(k % 500 != 499);  // and now and then a step without it
      if (k % 100 == 99) {
        const std::string d = first_difference(plain, ahead);
        ASSERT_EQ(d, "") << "after step " << k + 1;
        ASSERT_EQ(plain.rigid.vy, ahead.rigid.vy);
        ASSERT_EQ(plain.rigid.y_disp, ahead.rigid.y_disp);
      }
    }
    EXPECT_GT(ahead.rebuilds, 3);
    EXPECT_EQ(plain.rebuilds, ahead.rebuilds);
    EXPECT_EQ(plain.touching, ahead.touching);
  }
}

// A change by hand between steps (here: every powder stopped) reaches the next step once
// drop_ahead() is called, as it does without the look-ahead.
TEST(LookAhead, DropAheadTakesAChangeByHand) {
  Engine plain, ahead;
  setup(plain);
  setup(ahead);
  for (int k = 0; k < 30; ++k) {
    plain.step(false);
    ahead.step(true);
  }
  for (Engine* e : {&plain, &ahead})
    for (std::size_t i = 0; i < e->p.size(); ++i) e->p.vx[i] = e->p.vy[i] = 0.0;
  ahead.drop_ahead();
  for (int k = 0; k < 30; ++k) {
    plain.step(false);
    ahead.step(true);
  }
  EXPECT_EQ(first_difference(plain, ahead), "");
}

// The sums one powder at a time (CRUMBLE_SUMS = "scalar") against the lane set's gathers:
// the same run, bit for bit, on every lane set.
TEST(SumVariant, OnePowderAtATimeGivesTheSameRunAsTheLanes) {
  LaneGuard guard;
  for (const LaneSet s : available_lane_sets()) {
    set_lane_set(s);
    SCOPED_TRACE("lanes " + lane_set_name(s));
    Engine lanes, scalar;
    setup(lanes);
    setup(scalar);
    for (int k = 0; k < 400; ++k) {
      set_sum_variant(SumVariant::Lanes);
      lanes.step(true);
      set_sum_variant(SumVariant::Scalar);
      scalar.step(true);
      const std::string d = first_difference(lanes, scalar);
      ASSERT_EQ(d, "") << "after step " << k + 1;
    }
    EXPECT_GT(scalar.rebuilds, 3);
  }
}
