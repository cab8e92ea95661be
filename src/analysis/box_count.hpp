#pragma once
// Box-counting fractal dimension D_f of the crack powders (section 4, Fig. 4).
//
// Boxes tile the domain exactly: n columns (an integer) of width W / n and
// m = max(1, round(n H / W)) rows of height H / m, so a periodic wrap in x never
// cuts a box and no partial row at the top inflates N (a filled domain gives
// N = A / s^2 exactly). The boxes are nearly square (aspect about 1 +- 1/(2m));
// the size s of a box is sqrt(box area). N(s) is the number of boxes holding a
// point, or overlapped by a disc when radii are given. D_f is the least-squares
// slope of log N against log(1/s) over the fit window.
//
// Box sizes (defaults): n runs over integers in a geometric sequence from 1
// (one box column: the sample size) to floor(W / min_size), sizes_per_octave per factor of
// two, duplicates removed. min_size defaults to the mean disc diameter, or for bare
// points the median nearest-neighbour distance (one diameter for touching powders).
// Fit window (default): every size with s <= fit_max_fraction * min(W, H)
// (fit_max_fraction = 0.5; larger boxes see N saturate towards 1) and
// s >= fit_min_size (default 0: no lower cut, all the small sizes). Coincident
// points or zero radii give no length scale: min_size then falls back to W / 64.
#include <cstddef>
#include <span>
#include <vector>

#include "analysis/domain.hpp"

namespace crumble {

struct BoxCountOptions {
  bool periodic_x = false;        // wrap x into the domain; discs crossing x0/x1 wrap
  double min_size = 0;            // smallest box; 0: the default above
  int sizes_per_octave = 4;       // density of the geometric sequence of n
  std::vector<int> columns;       // explicit column counts n (overrides the sequence)
  double fit_max_fraction = 0.5;  // fit boxes with s <= this * min(W, H)
  double fit_min_size = 0;        // fit boxes with s >= this; 0: no lower cut
};

struct BoxCountResult {
  double fractal_dimension = 0;  // slope of log N vs log(1/s) over the fit window
  double intercept = 0;          // of that line (log N at s = 1)
  double r2 = 0;                 // of that line
  std::vector<double> sizes;     // box sides s, ascending
  std::vector<int> columns;      // n for each size
  std::vector<int> rows;         // m for each size
  std::vector<std::size_t> counts;  // N(s)
  std::size_t fit_first = 0, fit_last = 0;  // fit window: indices into sizes, inclusive
  double min_size = 0;           // the smallest size asked for (given or default)
};

// Points (radius empty) or discs (radius[i] >= 0, 0 counting as a point; same
// length as x). At most 2^24 columns or rows. Throws
// std::invalid_argument on an empty set, mismatched lengths, non-finite values,
// a centre outside the domain (in x only when not periodic), or a fit window with
// fewer than two sizes.
BoxCountResult box_count(std::span<const double> x, std::span<const double> y, std::span<const double> radius,
                         const Domain& domain, const BoxCountOptions& options = {});

// The rows m that go with n columns (see above).
int box_rows(const Domain& domain, int columns);

// The number of boxes of the n-column grid holding a point or overlapped by a disc.
std::size_t count_boxes(std::span<const double> x, std::span<const double> y, std::span<const double> radius,
                        const Domain& domain, bool periodic_x, int columns);

}  // namespace crumble
