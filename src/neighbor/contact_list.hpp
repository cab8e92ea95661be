#pragma once
// Flat half list of candidate pairs (within a_i + a_j + skin), one entry per pair, with
// the contact history stored beside it. A rebuild finds each pair's history in the old
// list through the particles' old slots, so it survives spatial re-sorting and wrap.
#include <cstdint>
#include <vector>

#include "contact/contact_law.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/cell_list.hpp"

namespace crumble {

// What the pair loop reads of a powder, in one 64-byte line: loaded whole for each side of
// 8 pairs and transposed, instead of 12 gathers from the particle arrays. The lines hold
// the half-step state the force pass needs: the force pass kicks each powder from its
// line (and may write the next step's line in its place: Engine::step's look-ahead).
struct alignas(64) PackedParticle {
  double x, y, vx, vy;
  double wr;  // omega * radius
  double r;   // radius
  double w;   // omega
  double pad;
};

// Powders of one boundary layer (the same group, not free) are never a pair: the layer
// moves as one body.
bool skip_pair(std::uint8_t gi, std::uint8_t gj);

struct ContactList {
  // Pair arrays (structure of arrays), ordered by i.
  std::vector<std::uint32_t> i, j;
  std::vector<std::int8_t> imx, imy;  // periodic image of j: add imx*lx, imy*ly to x_j, y_j
  std::vector<double> kh, pull;       // per-pair constants k_H, k_H d0^(3/2)
  std::vector<double> ds, dmax;       // history (ContactHistory)
  std::vector<double> fx, fy, fs;     // kernel outputs: force on i, tangential magnitude
  std::vector<std::uint8_t> touching; // kernel output: d > 0 this step

  // CSR: pairs with i == k are [istart[k], istart[k+1]); pairs with j == k are
  // jpairs[jstart[k] .. jstart[k+1]).
  std::vector<std::uint32_t> istart, jstart, jpairs;

  // Scratch of the force pass, not state (not saved): the particles packed for the pair
  // loop (see pack_particles), and one list per thread of the fused pass.
  std::vector<PackedParticle> packed;
  std::vector<std::vector<std::uint32_t>> deferred_scratch;

  std::size_t size() const { return i.size(); }

  // Rebuilds from the cell list; carries ds/dmax of pairs still listed. Pairs within
  // the fixed group or within the rigid group are left out (their forces cancel or
  // do nothing).
  void build(const Particles& p, const Box& box, const CellList& cells, double skin, const ContactParams& cp);

  // Keeps the current history for the next build() across a reordering of the
  // particles: the particle now at k was at order[k] (Particles::permute's order).
  // build() keeps it itself when the particles were not reordered.
  void save_history(const std::vector<std::uint32_t>& order);

 private:
  // The list at the last save: its pairs by i (CSR over the slots of then) with their
  // history, and the slot of then of each particle of now (empty: the same slots).
  // A pair (a, b) of the new list was there as (min, max) of its old slots: a scan of
  // that slot's few pairs finds it, with no search over the whole list.
  std::vector<std::uint32_t> saved_istart_, saved_j_, saved_slot_;
  std::vector<double> saved_ds_, saved_dmax_;
  std::vector<std::uint32_t> jfill_;  // scratch of the transposition: per thread, per particle
  bool saved_valid_ = false;
  void keep_history();
};

}  // namespace crumble
