#pragma once
// Flat half list of candidate pairs (within a_i + a_j + skin), one entry per pair, with
// the contact history stored beside it. History is keyed by particle ids, so it
// survives rebuilds, spatial re-sorting and periodic wrap.
#include <cstdint>
#include <vector>

#include "contact/contact_law.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/cell_list.hpp"

namespace crumble {

// What the pair loop reads of a powder, in one 64-byte line: loaded whole for each side of
// 8 pairs and transposed, instead of 12 gathers from the particle arrays.
struct alignas(64) PackedParticle {
  double x, y, vx, vy;
  double wr;  // omega * radius
  double r;   // radius
  double pad0, pad1;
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

  // Keys the current history by particle ids. Call before particles are reordered;
  // build() calls it itself when it was not called since the last build.
  void save_history(const Particles& p);

 private:
  struct Saved {
    std::uint64_t key;
    double ds, dmax;
  };
  struct KeyAt {
    std::uint64_t key;
    std::uint32_t at;  // position in saved_
  };
  // The pairs at the last save_history, in their list order (so that a rebuild, which
  // lists nearly the same pairs in nearly the same order, finds most of them a few
  // entries after the previous one), and their keys sorted, for the others.
  std::vector<Saved> saved_;
  std::vector<KeyAt> saved_index_;
  bool saved_valid_ = false;
};

}  // namespace crumble
