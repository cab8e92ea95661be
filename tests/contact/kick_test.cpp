// The half kick and drift of every lane set (contact/kick_lanes.inc) against the
// velocity Verlet formulas written out here: v += h F/m, omega += h T/I for free powders,
// the group velocity for the others, x += dt v, the packed line of each powder and the
// rebuild flag. 13 powders from an odd offset, so that full and masked groups of 4 and 8
// both run.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "contact/kick.hpp"
#include "contact/pair_block.hpp"
#include "support/lane_guard.hpp"

using namespace crumble;
using crumble::test::LaneGuard;

namespace {

struct Arrays {
  std::vector<std::uint8_t> g;
  std::vector<double> fx, fy, t, im, ii, x0, y0, r, vx, vy, w, x, y;
  std::vector<PackedParticle> p;
  explicit Arrays(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      g.push_back(static_cast<std::uint8_t>(i % 5 == 1 ? Group::Rigid : i % 7 == 3 ? Group::Fixed : Group::Free));
      fx.push_back(u(rng));
      fy.push_back(u(rng));
      t.push_back(1e-3 * u(rng));
      im.push_back(2.0 + u(rng));
      ii.push_back(5.0 + u(rng));
      x.push_back(u(rng));
      y.push_back(u(rng));
      x0.push_back(x.back() + 1e-3 * u(rng));
      y0.push_back(y.back() + 1e-3 * u(rng));
      r.push_back(0.1 + 0.01 * u(rng));
      vx.push_back(u(rng));
      vy.push_back(u(rng));
      w.push_back(u(rng));
    }
    p.assign(n, PackedParticle{-1, -1, -1, -1, -1, -1, -1, -1});
  }
  KickDrift q(double lim) {
    KickDrift k{0.25,      0.5,       0.7,       -0.3,      lim,       g.data(),  fx.data(), fy.data(),
                t.data(),  im.data(), ii.data(), x0.data(), y0.data(), r.data(),  vx.data(), vy.data(),
                w.data(),  x.data(),  y.data(),  p.data()};
    k.vx_f = 0.11;
    return k;
  }
};

}  // namespace

TEST(Kick, EveryLaneSetKicksDriftsAndPacksAsTheFormulas) {
  LaneGuard guard;
  constexpr std::size_t n = 16, i0 = 3, i1 = 16;
  for (const LaneSet s : available_lane_sets()) {
    set_lane_set(s);
    SCOPED_TRACE("lanes " + lane_set_name(s));
    Arrays a(n, 5), before(n, 5);
    KickDrift q = a.q(1.0);  // no powder moves 1 m: no rebuild
    EXPECT_EQ(kick_range<true>(q, i0, i1), 0);
    const double h = q.h, dt = q.dt, tol = 1e-15;
    for (std::size_t i = 0; i < n; ++i) {
      SCOPED_TRACE("powder " + std::to_string(i));
      if (i < i0) {  // outside the range: untouched
        EXPECT_EQ(a.vx[i], before.vx[i]);
        EXPECT_EQ(a.x[i], before.x[i]);
        EXPECT_EQ(a.p[i].x, -1.0);
        continue;
      }
      const auto g = static_cast<Group>(before.g[i]);
      const double vx = g == Group::Free ? before.vx[i] + h * before.fx[i] * before.im[i]
                        : g == Group::Rigid ? q.vx_r : q.vx_f;
      const double vy = g == Group::Free ? before.vy[i] + h * before.fy[i] * before.im[i]
                        : g == Group::Rigid ? q.vy_r : 0.0;
      const double w = g == Group::Free ? before.w[i] + h * before.t[i] * before.ii[i] : 0.0;
      EXPECT_NEAR(a.vx[i], vx, tol);
      EXPECT_NEAR(a.vy[i], vy, tol);
      EXPECT_NEAR(a.w[i], w, tol);
      EXPECT_NEAR(a.x[i], before.x[i] + dt * vx, tol);
      EXPECT_NEAR(a.y[i], before.y[i] + dt * vy, tol);
      // The packed line holds exactly the new state.
      const PackedParticle& pk = a.p[i];
      EXPECT_EQ(pk.x, a.x[i]);
      EXPECT_EQ(pk.y, a.y[i]);
      EXPECT_EQ(pk.vx, a.vx[i]);
      EXPECT_EQ(pk.vy, a.vy[i]);
      EXPECT_EQ(pk.wr, a.w[i] * a.r[i]);
      EXPECT_EQ(pk.r, a.r[i]);
      EXPECT_EQ(pk.w, a.w[i]);
      EXPECT_EQ(pk.pad, 0.0);
    }
    // The half kick alone leaves positions and packed lines.
    Arrays b(n, 5);
    KickDrift qb = b.q(1.0);
    EXPECT_EQ(kick_range<false>(qb, i0, i1), 0);
    for (std::size_t i = i0; i < i1; ++i) {
      EXPECT_EQ(b.vx[i], a.vx[i]);
      EXPECT_EQ(b.w[i], a.w[i]);
      EXPECT_EQ(b.x[i], before.x[i]);
      EXPECT_EQ(b.p[i].x, -1.0);
    }
  }
}

TEST(Kick, EveryLaneSetFlagsAPowderThatMovedPastHalfTheSkin) {
  LaneGuard guard;
  for (const LaneSet s : available_lane_sets()) {
    set_lane_set(s);
    SCOPED_TRACE("lanes " + lane_set_name(s));
    for (const std::size_t far : {std::size_t{3}, std::size_t{9}, std::size_t{15}}) {  // first, middle, masked tail
      Arrays a(16, 7);
      for (std::size_t i = 0; i < 16; ++i) {  // at rest, no force, at their reference
        a.vx[i] = a.vy[i] = a.fx[i] = a.fy[i] = 0.0;
        a.g[i] = static_cast<std::uint8_t>(Group::Free);
        a.x0[i] = a.x[i];
        a.y0[i] = a.y[i];
      }
      a.x0[far] = a.x[far] - 0.02;  // 2 cm from its reference; lim is (1 cm)^2
      KickDrift q = a.q(1e-4);
      EXPECT_EQ(kick_range<true>(q, 3, 16), 1) << "powder " << far;
      a.x0[far] = a.x[far];
      EXPECT_EQ(kick_range<true>(q, 3, 16), 0);
      a.x0[1] = a.x[1] - 0.02;  // outside the range: not seen
      EXPECT_EQ(kick_range<true>(q, 3, 16), 0);
    }
  }
}

// The force pass's kick (PassKick) reads the half-step state from the packed lines: the
// second half kick gives exactly what kick_range<false> gives from that state in the
// arrays, and the look-ahead writes into each free, unskipped powder's line exactly the
// line kick_range<true> writes from the kicked state (the same bits, so a step with the
// look-ahead is the step without it). The others' lines stay as they were.
TEST(Kick, EveryLaneSetsForcePassKickIsTheKickThenTheNextKickAndDrift) {
  LaneGuard guard;
  constexpr std::size_t n = 16, i0 = 3, i1 = 16;
  for (const LaneSet s : available_lane_sets()) {
    set_lane_set(s);
    SCOPED_TRACE("lanes " + lane_set_name(s));
    for (const bool ahead : {false, true}) {
      SCOPED_TRACE(ahead ? "ahead" : "kick only");
      Arrays a(n, 11);
      // The half-step state in the lines (pack_particles' layout); the arrays hold an
      // older state that the pass must not read.
      for (std::size_t i = 0; i < n; ++i) {
        a.p[i] = {a.x[i], a.y[i], a.vx[i], a.vy[i], a.w[i] * a.r[i], a.r[i], a.w[i], 0.0};
      }
      Arrays ref = a;  // kick_range on the same state in the arrays
      for (std::size_t i = 0; i < n; ++i) a.x[i] = a.y[i] = a.vx[i] = a.vy[i] = a.w[i] = -7.0;
      std::vector<std::uint8_t> skip(n, 0);
      skip[4] = skip[11] = skip[15] = 1;
      const std::vector<PackedParticle> lines = a.p;
      KickDrift kd = ref.q(1e-6);
      PassKick q{kd.h, kd.dt, kd.vx_r, kd.vy_r, kd.vx_f, kd.lim, a.g.data(), skip.data(),
                 a.fx.data(), a.fy.data(), a.t.data(), a.im.data(), a.ii.data(), a.x0.data(), a.y0.data(),
                 a.x.data(), a.y.data(), a.vx.data(), a.vy.data(), a.w.data(), a.p.data()};
      const int far = pass_fn(ahead)(q, i0, i1);
      EXPECT_EQ(kick_range<false>(kd, i0, i1), 0);
      const Arrays kicked = ref;  // the step's state
      int ref_far = 0;
      for (std::size_t i = i0; i < i1; ++i) {
        SCOPED_TRACE("powder " + std::to_string(i));
        EXPECT_EQ(a.x[i], kicked.x[i]);
        EXPECT_EQ(a.y[i], kicked.y[i]);
        EXPECT_EQ(a.vx[i], kicked.vx[i]);
        EXPECT_EQ(a.vy[i], kicked.vy[i]);
        EXPECT_EQ(a.w[i], kicked.w[i]);
        const bool look = ahead && a.g[i] == static_cast<std::uint8_t>(Group::Free) && skip[i] == 0;
        if (!look) {
          EXPECT_EQ(a.p[i].x, lines[i].x);
          EXPECT_EQ(a.p[i].vx, lines[i].vx);
          EXPECT_EQ(a.p[i].w, lines[i].w);
          continue;
        }
        ref_far |= kick_range<true>(kd, i, i + 1);
        const PackedParticle& got = a.p[i];
        const PackedParticle& want = ref.p[i];
        EXPECT_EQ(got.x, want.x);
        EXPECT_EQ(got.y, want.y);
        EXPECT_EQ(got.vx, want.vx);
        EXPECT_EQ(got.vy, want.vy);
        EXPECT_EQ(got.wr, want.wr);
        EXPECT_EQ(got.r, want.r);
        EXPECT_EQ(got.w, want.w);
        EXPECT_EQ(got.pad, 0.0);
      }
      for (std::size_t i = 0; i < i0; ++i) EXPECT_EQ(a.x[i], -7.0) << "outside the range";
      EXPECT_EQ(far, ahead ? ref_far : 0);
      if (ahead) {
        EXPECT_EQ(far, 1) << "x0 is 1e-3 m off, lim (1e-3 m)^2: some powder moved past it";
      }
    }
  }
}
