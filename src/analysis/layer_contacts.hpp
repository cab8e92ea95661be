#pragma once
// Touching pairs inside the black (fixed) and inside the gray (rigid) layer. The engine
// skips them (their forces cancel), so they are missing from its contact list; they
// never break, but they connect crack powders along a boundary, so the crack
// clusters (section 4) need them.
#include <cstdint>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace crumble {

// Sorted (lo id, hi id) pairs with overlap > 0 and both powders in the same non-free group.
std::vector<std::pair<std::int64_t, std::int64_t>> layer_contacts(const Particles& p, const Box& box);

}  // namespace crumble
