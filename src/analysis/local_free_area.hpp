#pragma once
// Local free area (beyond the paper; issue 24): eq. (4) made local, each powder's share
// of its radical cell that no disc covers, s_i = (A_i - pi a_i^2) / A_i, its distribution
// and how it differs where the cracks start.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/tessellation.hpp"

namespace crumble {

// s_i per powder (NaN for an empty cell). A_i - pi a_i^2 summed over all cells and
// divided by the strip's area is eq. (4)'s S_f of the strip. Throws if radius has not
// one value per cell.
std::vector<double> local_free_area(const Tessellation& t, std::span<const double> radius);

struct LocalFreeAreaOptions {
  double large_hole = 0.2;  // analysis.large_hole: s_i above it is a large hole
};

struct LocalFreeAreaStats {
  std::size_t powders = 0, crack_powders = 0;  // included, and of them crack powders
  double mean = 0, sd = 0;                     // of s_i over the included powders (sd: n - 1)
  double large_hole_fraction = 0;              // share with s_i > large_hole
  double crack_mean = 0;                       // mean s_i of the included crack powders (NaN without any)
  // Spearman's rank correlation of s_i with the crack flag (mid-ranks for ties; NaN
  // unless both crack and other powders are included): > 0 when cracks start where
  // the packing is loose.
  double crack_rank_correlation = 0;
};

// Over the powders with include[i] != 0 (and a finite s_i); crack empty or one flag
// per powder.
LocalFreeAreaStats local_free_area_stats(std::span<const double> s, std::span<const std::uint8_t> include,
                                         std::span<const std::uint8_t> crack, const LocalFreeAreaOptions& o);

}  // namespace crumble
