#pragma once
// Fragments after fracture (beyond the paper): the connected pieces of a contact
// network, the direct measure of crumbling. A piece is a set of powders joined by
// contacts; a powder touching nothing is a piece of one. run_analysis passes the
// unbroken network: the contacts of the start of fracture that still touch at its end
// (plus those inside the boundary layers).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/contact_pair.hpp"

namespace crumble {

struct FragmentResult {
  std::vector<std::size_t> sizes;  // powders per piece, largest first
  std::vector<int> label;          // per powder: its piece's index in sizes
  std::size_t count(std::size_t min_size) const;  // pieces of at least min_size powders
};

// ids[i]: id of powder i; contacts name ids. Throws std::invalid_argument on an unknown
// or duplicate id.
FragmentResult find_fragments(std::span<const std::int64_t> ids, std::span<const ContactPair> contacts);

}  // namespace crumble
