#pragma once
// Two-segment continuous piecewise-linear least-squares fit with a free breakpoint:
// Delta_g, where the slope of S_f against Delta changes (Fig. 5; cf. eq. 5).
//
//   y = y_break + slope_left  (x - breakpoint)   for x <= breakpoint
//   y = y_break + slope_right (x - breakpoint)   for x >= breakpoint
//
// Solved exactly: for a breakpoint at a data x the fit is linear (3 unknowns); for
// a breakpoint strictly between two neighbouring data x the optimum is the pair of
// separate line fits when their crossing lies in that interval, and otherwise lies
// at an end of it. Every candidate is tried; the smallest residual wins (the lowest
// breakpoint on a tie). O(n m) for n points with m distinct x.
#include <cstddef>
#include <span>

namespace crumble {

struct BreakpointOptions {
  // Distinct x values each segment must span, a point at the breakpoint counting
  // for both (>= 2, so each slope is determined).
  int min_side = 2;
};

struct BreakpointFit {
  double breakpoint = 0;
  double y_break = 0;                     // fitted y at the breakpoint
  double slope_left = 0, slope_right = 0;
  double intercept = 0;                   // left segment extended to x = 0
  double sse = 0, rms = 0;                // residual sum of squares, sqrt(sse / n)
};

// Throws std::invalid_argument on mismatched lengths, non-finite values, min_side
// < 2, or too few distinct x values (fewer than 2 min_side - 1).
BreakpointFit fit_breakpoint(std::span<const double> x, std::span<const double> y, const BreakpointOptions& options = {});

}  // namespace crumble
