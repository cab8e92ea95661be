#pragma once
// Restores the lane set (contact/pair_block.hpp) that a test changes with set_lane_set.
#include "contact/pair_block.hpp"

namespace crumble::test {
struct LaneGuard {
  LaneSet before = lane_set();
  ~LaneGuard() { set_lane_set(before); }
};
}  // namespace crumble::test
