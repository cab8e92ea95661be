#include "neighbor/cell_list.hpp"

#include <algorithm>
#include <cmath>

namespace crumble {

int CellList::cell_x(double x, const Box& box) const {
  int cx = static_cast<int>(std::floor((x - box.xlo) / cw));
  cx %= ncx;
  return cx < 0 ? cx + ncx : cx;
}

int CellList::cell_y(double y) const {
  int cy = static_cast<int>(std::floor((y - ylo) / ch));
  return std::clamp(cy, 0, ncy - 1);
}

void CellList::build(const Particles& p, const Box& box, double min_size) {
  const std::size_t n = p.size();
  ncx = std::max(1, static_cast<int>(std::floor(box.lx() / min_size)));
  cw = box.lx() / ncx;
  // In y the grid spans the particles (walls may move), or the box when periodic.
  double lo = box.ylo, hi = box.yhi;
  if (!box.periodic_y && n > 0) {
    const auto [mn, mx] = std::minmax_element(p.y.begin(), p.y.end());
    lo = std::min(lo, *mn);
    hi = std::max(hi, *mx);
  }
  ylo = lo;
  ncy = std::max(1, static_cast<int>(std::floor((hi - lo) / min_size)));
  ch = box.periodic_y ? (hi - lo) / ncy : std::max((hi - lo) / ncy, min_size);
  const std::size_t nc = static_cast<std::size_t>(ncx) * ncy;
  start.assign(nc + 1, 0);
  cell_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = static_cast<std::uint32_t>(cell_y(p.y[i]) * ncx + cell_x(p.x[i], box));
    cell_of[i] = c;
    ++start[c + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) start[c + 1] += start[c];
  items.resize(n);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) items[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

void CellList::follow_sort() {
  std::vector<std::uint32_t> c(cell_of.size());
  for (std::size_t k = 0; k < items.size(); ++k) c[k] = cell_of[items[k]];
  cell_of.swap(c);
  for (std::size_t k = 0; k < items.size(); ++k) items[k] = static_cast<std::uint32_t>(k);
}

int CellList::stencil(int c, bool periodic_y, int out[9]) const {
  const int cx = c % ncx, cy = c / ncx;
  int m = 0;
  if (ncx >= 3 && (ncy >= 3 || !periodic_y)) {
    // No cell can appear twice: the same cells, in the same order, without the search.
    for (int dy = -1; dy <= 1; ++dy) {
      int yy = cy + dy;
      if (periodic_y) {
        yy = yy < 0 ? yy + ncy : (yy >= ncy ? yy - ncy : yy);
      } else if (yy < 0 || yy >= ncy) {
        continue;
      }
      const int xl = cx == 0 ? ncx - 1 : cx - 1, xr = cx == ncx - 1 ? 0 : cx + 1;
      out[m++] = yy * ncx + xl;
      out[m++] = yy * ncx + cx;
      out[m++] = yy * ncx + xr;
    }
    return m;
  }
  for (int dy = -1; dy <= 1; ++dy) {
    int yy = cy + dy;
    if (periodic_y) {
      yy = (yy + ncy) % ncy;
    } else if (yy < 0 || yy >= ncy) {
      continue;
    }
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = (cx + dx + ncx) % ncx;
      const int cc = yy * ncx + xx;
      if (std::find(out, out + m, cc) == out + m) out[m++] = cc;
    }
  }
  return m;
}

}  // namespace crumble
