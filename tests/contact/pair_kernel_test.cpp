// The fast path (flat list, SIMD loop, gather) against the plain reference kernel,
// for every lane set this build and CPU run, and bitwise determinism across thread counts.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "contact/pair_block.hpp"
#include "support/lane_guard.hpp"
#include "protocol/bench_system.hpp"
#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
void setup(Engine& e, KernelKind k, double chi, FrictionCap cap = FrictionCap::Magnitude) {
  random_packing(e, 14, 12, 1e-4, 0.03, 0.3, 11, false, 1.99, 0.01);
  e.cp = paper_contact(chi, 8e-5, 5e-5);
  e.cp.cap_mode = cap;
  e.set.dt = 1e-8;
  e.set.skin = 1e-6;  // rebuilds (and re-sorts) every few dozen steps
  e.set.kernel = k;
  e.walls = {FlatWall{0.0, 0, false}, FlatWall{e.box.yhi, 0, true}};
  e.init();
}
}  // namespace

TEST(PairKernel, FastPathMatchesReference) {
  LaneGuard guard;
  ASSERT_FALSE(available_lane_sets().empty());
  for (const LaneSet lanes : available_lane_sets()) {
    set_lane_set(lanes);
    SCOPED_TRACE("lanes " + lane_set_name(lanes));
    for (const auto& [chi, cap] : {std::pair{0.0, FrictionCap::Magnitude}, std::pair{2.0, FrictionCap::Magnitude},
                                   std::pair{2.0, FrictionCap::Shifted}, std::pair{2.0, FrictionCap::Repulsive}}) {
      Engine fast, ref;
      setup(fast, KernelKind::Fast, chi, cap);
      setup(ref, KernelKind::Reference, chi, cap);
      EXPECT_EQ(fast.touching, ref.touching);
      for (int k = 0; k < 6; ++k) {
        fast.run(100);
        ref.run(100);
      }
      ASSERT_GT(fast.rebuilds, 1);
      // Compare by id (the fast path re-sorts). Tolerance: summation order
      // differs, and the adhesion branch can flip on a rounding difference;
      // 1e-9 of a radius.
      std::vector<std::size_t> at(fast.p.size());
      for (std::size_t i = 0; i < fast.p.size(); ++i) at[fast.p.id[i]] = i;
      double worst = 0;
      for (std::size_t r = 0; r < ref.p.size(); ++r) {
        const std::size_t f = at[ref.p.id[r]];
        worst = std::max({worst, std::fabs(fast.box.wrap_x(fast.p.x[f]) - ref.box.wrap_x(ref.p.x[r])),
                          std::fabs(fast.p.y[f] - ref.p.y[r])});
      }
      EXPECT_LT(worst, 1e-13) << "chi " << chi << " cap " << int(cap);
      EXPECT_EQ(fast.touching, ref.touching);
      EXPECT_GT(fast.touching, 50u);
    }
  }
}

// The scalar copy is always built; a build for this machine also runs its
// widest lanes.
TEST(PairKernel, LaneSetsOfThisBuildAndCpu) {
  const auto av = available_lane_sets();
  ASSERT_FALSE(av.empty());
  EXPECT_EQ(av.front(), LaneSet::Scalar);
  EXPECT_EQ(lane_set(), av.back()) << "the widest is the default (CRUMBLE_LANES unset)";
  for (const LaneSet s : av) EXPECT_EQ(lane_width(s), s == LaneSet::AVX512 ? 8 : s == LaneSet::AVX2 ? 4 : 1);
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    EXPECT_NE(std::find(av.begin(), av.end(), LaneSet::AVX2), av.end()) << "an AVX2 CPU runs the AVX2 copy";
  }
  EXPECT_THROW(set_lane_set(static_cast<LaneSet>(7)), std::invalid_argument);
}

TEST(PairKernel, BitwiseIdenticalForOneAndTwoThreads) {
  LaneGuard guard;
  for (const LaneSet lanes : available_lane_sets()) {
    set_lane_set(lanes);
    SCOPED_TRACE("lanes " + lane_set_name(lanes));
    auto run = [](int threads) {
      omp_set_num_threads(threads);
      Engine e;
      BenchSpec s;
      s.per_row = 80;  // 6,400 powders: above parallel_min, so two threads
                       // really split the loops
      s.rows = 80;
      s.chi = 1.0;
      s.v_sigma = 0.5;
      make_bench_system(e, s);
      e.set.skin = 1e-6;  // many list rebuilds and re-sorts within the run
      e.init();
      e.run(600);
      return e;
    };
    const int before = omp_get_max_threads();
    const Engine a = run(1), b = run(2);
    omp_set_num_threads(before);
    ASSERT_GT(a.rebuilds, 1);
    crumble::test::expect_same_state(a, b);
  }
}
