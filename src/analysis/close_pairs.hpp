#pragma once
// The pairs of points closer than a distance, periodic in x (minimum image), open in y:
// the neighbours of the non-affine motion and the contacts of the rigidity measures.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace crumble {

// Pairs (i, j), i < j, of the powders with include[i] and include[j] (empty: all) at a
// minimum-image distance below reach, sorted. reach must be at most half the width.
std::vector<std::pair<std::uint32_t, std::uint32_t>> close_pairs(std::span<const double> x, std::span<const double> y,
                                                                 double xlo, double xhi, double reach,
                                                                 std::span<const std::uint8_t> include = {});

// The pairs whose discs overlap: distance below radius_i + radius_j (the engine's
// touching contacts of a state).
std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_pairs(std::span<const double> x,
                                                                       std::span<const double> y,
                                                                       std::span<const double> radius, double xlo,
                                                                       double xhi);

}  // namespace crumble
