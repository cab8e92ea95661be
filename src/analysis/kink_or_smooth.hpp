#pragma once
// Sudden or gradual? The paper: D_f "seems to begin increasing not monotonously but
// suddenly", and S_f's slope "is changed at a particular point of Delta, Delta_g".
// A measure against Delta is fitted by the two-segment line with a free breakpoint
// (analysis/breakpoint.hpp: 4 parameters) and by smooth polynomials of degree 1 to 3
// (2 to 4 parameters), on every point (each seed of each Delta), and the two are
// compared by the small-sample Akaike criterion (Hurvich and Tsai 1989):
//   AICc = n ln(SSE / n) + 2K + 2K(K + 1) / (n - K - 1),  K = parameters + 1 (the noise).
// delta_aicc = AICc(best smooth) - AICc(kink): > 0 favours the kink, > 2 clearly
// (Burnham and Anderson's scale); < 0 favours a smooth change.
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include "analysis/breakpoint.hpp"

namespace crumble {

struct KinkOrSmooth {
  BreakpointFit kink;          // the two-segment fit of every point
  double kink_aicc = 0;
  int smooth_degree = 1;       // the smooth polynomial with the lowest AICc
  double smooth_aicc = 0;
  double delta_aicc = 0;       // smooth_aicc - kink_aicc
  std::size_t n = 0;           // points
};

// Needs at least 4 distinct x and 9 points (so that AICc of 5 fitted quantities is
// finite); throws std::invalid_argument otherwise or on non-finite values.
KinkOrSmooth kink_or_smooth(std::span<const double> x, std::span<const double> y);

// Least-squares polynomial of the given degree (0..3) through (x, y): its residual sum of
// squares. Throws std::invalid_argument with fewer than degree + 1 distinct x.
double polynomial_sse(std::span<const double> x, std::span<const double> y, int degree);

// The same comparison on `samples` bootstrap resamples of the seeds (each Delta's values
// drawn with replacement), for the spread of the answer and of the breakpoint.
struct KinkBootstrap {
  std::size_t samples = 0;
  double kink_share = 0;                  // share of resamples with delta_aicc > 0
  double breakpoint_mean = 0, breakpoint_sd = 0, breakpoint_p16 = 0, breakpoint_p84 = 0;
};
KinkBootstrap bootstrap_kink(const std::map<double, std::vector<double>>& by_delta, int samples, std::uint64_t seed);

}  // namespace crumble
