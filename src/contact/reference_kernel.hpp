#pragma once
// Plain reference: all pairs by brute force, minimum image, history in an ordered
// map by particle ids, forces scattered directly. Slow; used to test the fast path.
#include <array>
#include <cstdint>
#include <map>
#include <utility>

#include "contact/contact_law.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

namespace crumble {

struct ReferenceKernel {
  std::map<std::pair<std::int64_t, std::int64_t>, ContactHistory> history;
  // Contact virial of the last compute(): sum over touching pairs of l (x) F, l = r_j - r_i
  // and F the force on j: {xx, yy, xy} [N m].
  std::array<double, 3> virial{};
  // Overwrites p.fx, p.fy, p.torque; returns the number of touching pairs.
  std::size_t compute(Particles& p, const Box& box, const ContactParams& cp, double dt);
};

}  // namespace crumble
