#include "analysis/layer_contacts.hpp"

#include <algorithm>

#include "neighbor/cell_list.hpp"

namespace crumble {

std::vector<std::pair<std::int64_t, std::int64_t>> layer_contacts(const Particles& p, const Box& box) {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  if (p.size() == 0) return out;
  const double amax = *std::max_element(p.radius.begin(), p.radius.end());
  CellList cells;
  cells.build(p, box, 2.0 * amax);
  int st[9];
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p.group_of(a) == Group::Free) continue;
    const int m = cells.stencil(static_cast<int>(cells.cell_of[a]), box.periodic_y, st);
    for (int s = 0; s < m; ++s)
      for (std::uint32_t q = cells.start[st[s]]; q < cells.start[st[s] + 1]; ++q) {
        const std::size_t b = cells.items[q];
        if (b <= a || p.group[b] != p.group[a]) continue;
        double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
        dx += box.image_shift_x(dx);
        dy += box.image_shift_y(dy);
        const double sa = p.radius[a] + p.radius[b];
        if (dx * dx + dy * dy < sa * sa) out.push_back(std::minmax(p.id[a], p.id[b]));
      }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace crumble
