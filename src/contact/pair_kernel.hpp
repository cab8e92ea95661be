#pragma once
// Fast path: one branch-free SIMD loop over the flat pair list computes each pair's
// force into per-pair arrays; a gather then sums them per particle in a fixed order
// (deterministic for any thread count, no atomics).
#include <cstddef>

#include "contact/contact_law.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/contact_list.hpp"

namespace crumble {

// Fills cl.fx/fy/fs/touching and updates history; returns the number of touching pairs.
std::size_t pair_forces(const Particles& p, const Box& box, ContactList& cl, const ContactParams& cp, double dt);

// Sums the per-pair forces into p.fx, p.fy, p.torque (overwrites them).
void gather_forces(Particles& p, const ContactList& cl);

}  // namespace crumble
