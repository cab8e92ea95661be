#pragma once
// Placements that cannot be right, refused before any work (exit 2): powders that
// overlap by more than allowed, powders outside a box closed by walls (or cutting into
// a wall by more than allowed), more powder area than box area, a box narrower than
// twice the interaction range. Used for particle files and for the grid sample.
#include <cstddef>
#include <functional>
#include <string>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace crumble {

struct PlacementRules {
  // Largest overlap allowed, as a fraction of a_i + a_j (pairs) and of a_i (a wall:
  // the overlap with the powder's mirror image is twice the wall overlap, over 2 a_i).
  double max_overlap = 0.0;
  bool closed_y = true;       // walls at box.ylo and box.yhi
  double skin = 0.0;          // neighbour skin [m], for the box width check
  std::string limit_name;     // e.g. "output.max_overlap = 0.2" (messages)
  std::function<std::string(std::size_t)> name;  // powder k in messages, e.g. "pair.csv:3"
  std::string hint;           // appended to messages
};

// Throws ConfigError naming the powders and the rule.
void check_placement(const Particles& p, const Box& box, const PlacementRules& rules);

}  // namespace crumble
