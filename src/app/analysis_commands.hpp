#pragma once
// Analysis subcommands of the `crumble` executable (section 4). Each returns the
// process exit code: 0 success, 1 runtime failure, 2 bad input.
#include <string>

namespace crumble {

// `crumble boxcount POINTS.csv [--domain x0,x1,y0,y1] [--periodic-x]`: box-counting
// dimension of the points (CSV header with x and y, optional radius: discs; other
// columns ignored). domain empty: the bounding box of the points or discs (a zero
// extent is padded to a square). Prints one JSON object to stdout: fractal_dimension,
// r2, box_sizes, counts, columns, fit_window {first, last, min_size, max_size},
// min_size, points, domain, periodic_x. Errors go to stderr naming the file and line.
int boxcount_command(const std::string& csv, const std::string& domain, bool periodic_x);

}  // namespace crumble
