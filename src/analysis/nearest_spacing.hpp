#pragma once
// Median nearest-neighbour distance of a point set: the default smallest box size
// for box counting of powder centres (about one diameter for touching powders).
#include <span>

#include "analysis/domain.hpp"

namespace crumble {

// Uses the minimum image in x when periodic_x (period = domain width). Points must
// lie in the domain (x wrapped first when periodic). Returns 0 for fewer than two
// points. O(N) on average with a uniform cell grid.
double median_nearest_spacing(std::span<const double> x, std::span<const double> y, const Domain& domain,
                              bool periodic_x);

}  // namespace crumble
