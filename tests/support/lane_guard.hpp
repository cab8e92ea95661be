#pragma once
// Restores the lane set and the sum variant (contact/pair_block.hpp) that a test changes
// with set_lane_set or set_sum_variant.
#include "contact/pair_block.hpp"

namespace crumble::test {
struct LaneGuard {
  LaneSet before = lane_set();
  SumVariant sums = sum_variant();
  ~LaneGuard() {
    set_lane_set(before);
    set_sum_variant(sums);
  }
};
}  // namespace crumble::test
