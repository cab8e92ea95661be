#pragma once
// Uniform cell grid over the box for neighbour search (periodic in x, optionally in y).
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace crumble {

class CellList {
 public:
  // Bins all particles into cells at least min_size wide.
  void build(const Particles& p, const Box& box, double min_size);
  // The particles were just reordered by `items` (Particles::permute(items)): each keeps
  // its cell, and items becomes 0, 1, ... The same lists as build() would make now.
  void follow_sort();

  int ncx = 0, ncy = 0;
  double cw = 0, ch = 0;
  double ylo = 0;                        // lower edge of the grid in y
  std::vector<std::uint32_t> start;      // CSR over cells, size ncx*ncy+1
  std::vector<std::uint32_t> items;      // particle indices, grouped by cell
  std::vector<std::uint32_t> cell_of;    // cell of each particle

  int cell_x(double x, const Box& box) const;
  int cell_y(double y) const;
  // The distinct neighbouring cells of cell c (itself included), in a fixed order.
  int stencil(int c, bool periodic_y, int out[9]) const;
};

}  // namespace crumble
