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
// Fit window, chosen from the data: sizes with
//   s <= fit_max_fraction * extent      (finite-size end: fit_max_fraction = 0.5;
//                                        larger boxes see N saturate towards 1; extent
//                                        = min(W, H, the larger side of the set's
//                                        bounding box)), and
//   n / N_c(s) >= min_occupancy         (saturated end: N_c counts the boxes holding a
//                                        centre; below that occupancy most boxes hold a
//                                        point or two and the slope falls towards 0; for
//                                        discs the same cut keeps boxes several discs
//                                        wide, where disc thickness no longer adds to
//                                        N), and s >= fit_min_size (default 0).
// With Poisson points the local slope at occupancy 4 is 0.93 (line) and 1.85 (filled
// square), against 0.997 and 1.99 at 8: min_occupancy = 8 by default. (Evenly spaced
// points, like a chain of touching powders, saturate sharply at their spacing; the cut
// is conservative for them.) When fewer than three sizes
// pass, the three largest sizes within the finite-size cut are used and
// window_relaxed is set. Coincident points or zero radii give no length scale:
// min_size then falls back to W / 64.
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
  double min_occupancy = 8;       // fit boxes with (centres) / (boxes holding a centre) >= this; 0: off
};

struct BoxCountResult {
  double fractal_dimension = 0;  // slope of log N vs log(1/s) over the fit window
  double intercept = 0;          // of that line (log N at s = 1)
  double r2 = 0;                 // of that line
  std::vector<double> sizes;     // box sides s, ascending
  std::vector<int> columns;      // n for each size
  std::vector<int> rows;         // m for each size
  std::vector<std::size_t> counts;  // N(s)
  std::vector<std::size_t> centre_counts;  // N_c(s): boxes holding a centre (= counts for points)
  std::size_t fit_first = 0, fit_last = 0;  // fit window: indices into sizes, inclusive
  bool window_relaxed = false;   // too few sizes passed the cuts: the three largest used
  double extent = 0;             // the finite-size scale (see above)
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
