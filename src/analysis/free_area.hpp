#pragma once
// Fractional free area S_f (eq. 4) and mean coordination of a packing.
#include <cstddef>
#include <span>
#include <vector>

#include "analysis/contact_pair.hpp"

namespace crumble {

// Eq. (4): S_f = (V - sum_i pi a_i^2) / V, V the sample area (width times the
// height between the boundary walls). Throws std::invalid_argument unless V > 0
// and every radius is finite and >= 0.
double free_area_fraction(std::span<const double> radius, double area);

// Contacts per powder, contact pairs holding indices 0 .. n-1; a pair listed twice
// (in either order) counts once. Throws std::invalid_argument on an index out of
// range or a self-contact.
std::vector<int> coordination_numbers(std::size_t n, std::span<const ContactPair> contacts);

// Mean of coordination_numbers: 2 (distinct contacts) / n. Throws if n == 0.
double mean_coordination(std::size_t n, std::span<const ContactPair> contacts);

}  // namespace crumble
