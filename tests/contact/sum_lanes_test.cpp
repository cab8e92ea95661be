// The per-powder force sums of every lane set (contact/sum_lanes.inc) against the sum
// written out here, bit for bit: pairs as i in pair order, then pairs as j in pair order,
// (with the lane set's gathers and one powder at a time, CRUMBLE_SUMS) on a list with
// irregular counts (0 to 11 pairs a side, more than a vector's lanes),
// forces of both signs and some -0.0, over ranges that start at odd offsets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "contact/pair_block.hpp"
#include "support/lane_guard.hpp"

using namespace crumble;
using crumble::test::LaneGuard;

namespace {
struct List {
  std::vector<std::uint32_t> is, js, jp;
  std::vector<double> fx, fy, fs, r;
  // n powders; powder a has c_i(a) pairs as i and c_j(a) as j (random; the pairs as j
  // point at random pairs, in increasing order as a real list's do).
  List(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> count(0, 11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    is.push_back(0);
    for (std::size_t a = 0; a < n; ++a)
      is.push_back(is.back() + static_cast<std::uint32_t>(count(rng) % (a % 7 == 0 ? 12 : 5)));
    const std::size_t m = is.back();
    for (std::size_t k = 0; k < m; ++k) {
      fx.push_back(k % 13 == 0 ? -0.0 : u(rng));
      fy.push_back(k % 17 == 0 ? 0.0 : u(rng) * 1e-3);
      fs.push_back(u(rng) * 1e5);
    }
    std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(m - 1));
    js.push_back(0);
    for (std::size_t a = 0; a < n; ++a) {
      const int c = count(rng) % (a % 5 == 0 ? 12 : 5);
      std::vector<std::uint32_t> ks;
      for (int q = 0; q < c; ++q) ks.push_back(pick(rng));
      std::sort(ks.begin(), ks.end());
      jp.insert(jp.end(), ks.begin(), ks.end());
      js.push_back(static_cast<std::uint32_t>(jp.size()));
      r.push_back(1e-4 * (1.0 + 0.1 * u(rng)));
    }
  }
};
}  // namespace

TEST(SumLanes, EveryLaneSetSumsEachPowderInItsOrderBitForBit) {
  LaneGuard guard;
  constexpr std::size_t n = 203;
  const List l(n, 9);
  std::size_t lanes_seen = 0;
  for (const LaneSet s : available_lane_sets())
    for (const SumVariant v : {SumVariant::Lanes, SumVariant::Scalar}) {
      set_lane_set(s);
      set_sum_variant(v);
      SCOPED_TRACE("lanes " + lane_set_name(s) + ", sums " + sum_variant_name(v));
      ++lanes_seen;
      for (const auto& [a0, a1] : {std::pair<std::size_t, std::size_t>{0, n}, {3, 200}, {5, 12}, {7, 8}, {9, 9}}) {
        std::vector<double> px(n, -9.0), py(n, -9.0), pt(n, -9.0);
        const SumData g{l.is.data(), l.js.data(), l.jp.data(), l.fx.data(), l.fy.data(),
                        l.fs.data(), l.r.data(),  px.data(),   py.data(),   pt.data()};
        sum_fn()(g, a0, a1);
        for (std::size_t a = 0; a < n; ++a) {
          SCOPED_TRACE("powder " + std::to_string(a));
          if (a < a0 || a >= a1) {
            EXPECT_EQ(px[a], -9.0) << "outside the range: untouched";
            continue;
          }
          double sx = 0.0, sy = 0.0, ts = 0.0;
          for (std::uint32_t k = l.is[a]; k < l.is[a + 1]; ++k) {
            sx += l.fx[k];
            sy += l.fy[k];
            ts += l.fs[k];
          }
          for (std::uint32_t q = l.js[a]; q < l.js[a + 1]; ++q) {
            sx -= l.fx[l.jp[q]];
            sy -= l.fy[l.jp[q]];
            ts += l.fs[l.jp[q]];
          }
          // Bit for bit, sign of zero included.
          EXPECT_EQ(std::signbit(px[a]), std::signbit(sx));
          EXPECT_EQ(px[a], sx);
          EXPECT_EQ(py[a], sy);
          EXPECT_EQ(pt[a], l.r[a] * ts);
        }
      }
    }
  EXPECT_GE(lanes_seen, 1u);
}
