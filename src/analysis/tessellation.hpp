#pragma once
// The radical (power) tessellation of discs in a strip periodic in x and closed in y:
// each powder's cell is the set of points whose power |q - c_i|^2 - a_i^2 is lowest for
// it. Cells are straight-edged and tile the strip exactly; the face between two cells is
// perpendicular to the line joining their centres. Built with voro++ (Debian voro++-dev).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace crumble {

struct CellFace {
  std::size_t neighbour = 0;  // index of the powder on the other side (an image of it in x)
  double nx = 0, ny = 0;      // unit normal, outward: the direction of the bond to that powder
  double length = 0;          // edge length
};

struct Tessellation {
  double xlo = 0, xhi = 1, ylo = 0, yhi = 1;  // the strip: periodic in x, closed at ylo and yhi
  std::vector<double> area;                   // cell area per powder (0: an empty cell)
  // 1 when the cell touches y = ylo or yhi (its shape there is the strip's, not the
  // packing's) or is empty; such powders are left out of the statistics.
  std::vector<std::uint8_t> edge;
  std::vector<std::size_t> first;  // faces of powder i: faces[first[i] .. first[i + 1])
  std::vector<CellFace> faces;     // faces with other powders only (the y bounds are not listed)

  std::size_t size() const { return area.size(); }
  std::span<const CellFace> faces_of(std::size_t i) const {
    return std::span<const CellFace>(faces).subspan(first[i], first[i + 1] - first[i]);
  }
};

// Tessellation of discs (x_i, y_i, a_i) in [xlo, xhi) (periodic; x is wrapped) x [ylo, yhi].
// Throws std::invalid_argument unless there is at least one powder, xhi > xlo, yhi > ylo,
// every radius is finite and >= 0 and every y_i lies in [ylo, yhi].
Tessellation radical_tessellation(std::span<const double> x, std::span<const double> y, std::span<const double> radius,
                                  double xlo, double xhi, double ylo, double yhi);

}  // namespace crumble
