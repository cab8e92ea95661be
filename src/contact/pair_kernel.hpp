#pragma once
// Fast path: one branch-free SIMD loop over the flat pair list (8 pairs at a time with
// AVX-512, 4 with AVX2 + FMA, reading each powder as one packed 64-byte line) computes each pair's force
// into per-pair arrays; a gather then sums them per particle in a fixed order
// (deterministic for any thread count, no atomics). docs/performance.md has the story.
#include <cstddef>

#include "contact/contact_law.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/contact_list.hpp"

namespace crumble {

// Copies what the pair loop reads of each powder into cl.packed (one 64-byte line per
// powder). Engine::step writes cl.packed in its kick-drift pass instead.
void pack_particles(const Particles& p, ContactList& cl);

// Fills cl.fx/fy/fs/touching and updates history; returns the number of touching pairs.
// advance = false leaves the tangential displacement where it is (no vt dt added): the
// initial force pass before the first step. Packs the particles itself.
std::size_t pair_forces(const Particles& p, const Box& box, ContactList& cl, const ContactParams& cp, double dt,
                        bool advance = true);

// Sums the per-pair forces into p.fx, p.fy, p.torque (overwrites them).
void gather_forces(Particles& p, const ContactList& cl);

// The half kick v += h F/m, omega += h T/I that the fused pass can apply to each powder
// as soon as its force is summed (Engine::kick, without the walls and the gray body),
// from the half-step state in cl.packed (contact/kick.hpp, PassKick).
struct HalfKick {
  double h;
  double vx_rigid, vy_rigid;  // velocity given to Group::Rigid powders
  double vx_fixed = 0.0;      // x velocity given to Group::Fixed powders
  // Look-ahead: also the next step's first half kick and drift (step dt) of the free
  // powders whose skip byte is 0, into cl.packed, checked against (x0, y0) and lim.
  bool ahead = false;
  double dt = 0.0, lim = 0.0;
  const std::uint8_t* skip = nullptr;
  const double* x0 = nullptr;
  const double* y0 = nullptr;
};

// pair_forces + gather_forces (+ the half kick when kick != nullptr) in one parallel
// region: the pair loop runs in blocks, and each powder is summed right after the block
// that holds its last pair, while that block is still in cache. The same per-pair and
// per-powder arithmetic whatever the thread count. packed_fresh: cl.packed already holds
// the present state of p (otherwise it is packed first). With kick->ahead, *moved_far is
// set to whether a powder drifted ahead moved more than sqrt(lim) from (x0, y0).
std::size_t pair_forces_gather(Particles& p, const Box& box, ContactList& cl, const ContactParams& cp, double dt,
                               bool advance, const HalfKick* kick, bool packed_fresh = false,
                               int* moved_far = nullptr);

}  // namespace crumble
