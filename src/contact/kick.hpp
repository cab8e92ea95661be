#pragma once
// The velocity Verlet half kick (and, fused with it, the drift) over a range of powders:
// Engine::kick, Engine::kick_drift and the fused force pass (pair_kernel.cpp) all run
// kick_range, so a powder gets the same arithmetic whichever pass kicks it. It is
// compiled once per lane set with the pair loop (kick_lanes.inc, included by
// pair_block.inc) and runs the lanes of the pair loop's set (lane_set()). It lives in
// contact/ with the pair loop it is compiled with; integrate/ includes it.
#include <cstddef>
#include <cstdint>

#include "core/particles.hpp"
#include "neighbor/contact_list.hpp"

namespace crumble {

// Inputs and outputs of kick_range. With Drift: also x += dt v, the packed copy P for the
// pair loop and the displacement check against (X0, Y0).
struct KickDrift {
  double h, dt, vx_r, vy_r, lim;  // half step, step, Group::Rigid velocity, (skin/2)^2
  const std::uint8_t* G;
  const double *FX, *FY, *T, *IM, *II, *X0, *Y0, *R;
  double *VX, *VY, *W, *X, *Y;
  PackedParticle* P;
  double vx_f = 0.0;  // Group::Fixed x velocity (0 but for boundary.split_drive)
};

// Kicks the powders [i0, i1) (and drifts them, with Drift); returns 1 if one of them
// moved more than sqrt(lim) from (X0, Y0).
using KickFn = int (*)(const KickDrift&, std::size_t, std::size_t);
KickFn kick_fn(bool drift);  // the lane set's kick (contact/lane_set.cpp)

template <bool Drift>
inline int kick_range(const KickDrift& q, std::size_t i0, std::size_t i1) {
  return kick_fn(Drift)(q, i0, i1);
}

// The force pass's kick (contact/pair_kernel.cpp). Each powder's half-step state
// (x, y, vx, vy, omega) is read from its packed line P, and the second half kick (Engine::
// kick's arithmetic) gives the step's state, written to X, Y, VX, VY, W. With ahead, every
// free powder whose S byte is 0 also gets the next step's first half kick and drift
// (kick_range<true>'s arithmetic on that state) written into its line in place: its
// line is not read again in this pass (Engine::step's look-ahead).
struct PassKick {
  double h, dt, vx_r, vy_r, vx_f, lim;  // half step, step, Rigid and Fixed velocities, (skin/2)^2
  const std::uint8_t *G, *S;           // groups; powders to leave out of the look-ahead
  const double *FX, *FY, *T, *IM, *II, *X0, *Y0;
  double *X, *Y, *VX, *VY, *W;
  PackedParticle* P;
};

// Kicks the powders [i0, i1); with ahead returns 1 if one of the powders it drifted moved
// more than sqrt(lim) from (X0, Y0).
using PassFn = int (*)(const PassKick&, std::size_t, std::size_t);
PassFn pass_fn(bool ahead);  // the lane set's (contact/lane_set.cpp)

}  // namespace crumble
