#include "analysis/tessellation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <voro++/voro++.hh>

namespace crumble {

// voro++ is 3D: the strip becomes a slab of thickness t (closed in z, all centres at
// z = 0), so every cell is a prism over the 2D radical cell: area = volume / t, and the
// faces other than the two z faces are the 2D cell's edges (length = face area / t).
Tessellation radical_tessellation(std::span<const double> x, std::span<const double> y, std::span<const double> radius,
                                  double xlo, double xhi, double ylo, double yhi) {
  const std::size_t n = x.size();
  if (n == 0 || y.size() != n || radius.size() != n)
    throw std::invalid_argument("radical_tessellation: need x, y, radius of equal, non-zero length");
  if (!(xhi > xlo) || !(yhi > ylo) || !std::isfinite(xhi - xlo) || !std::isfinite(yhi - ylo))
    throw std::invalid_argument("radical_tessellation: need xhi > xlo and yhi > ylo");
  double mean_r = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(radius[i] >= 0) || !std::isfinite(radius[i]) || !std::isfinite(x[i]))
      throw std::invalid_argument("radical_tessellation: powder " + std::to_string(i) +
                                  ": radius must be finite and >= 0, x finite");
    if (!(y[i] >= ylo && y[i] <= yhi))
      throw std::invalid_argument("radical_tessellation: powder " + std::to_string(i) + " lies outside [ylo, yhi]");
    mean_r += radius[i] / static_cast<double>(n);
  }
  const double lx = xhi - xlo, ly = yhi - ylo;
  // About four powders per block (voro++'s search grid); one block deep in z.
  const double s = std::sqrt(lx * ly * 4.0 / static_cast<double>(n));
  const int bx = std::max(1, static_cast<int>(lx / s)), by = std::max(1, static_cast<int>(ly / s));
  const double t = mean_r > 0 ? 2.0 * mean_r : s;
  voro::container_poly con(xlo, xhi, ylo, yhi, -0.5 * t, 0.5 * t, bx, by, 1, true, false, false, 8);
  for (std::size_t i = 0; i < n; ++i) {
    double xi = x[i] - lx * std::floor((x[i] - xlo) / lx);
    if (xi >= xhi) xi -= lx;
    con.put(static_cast<int>(i), xi, y[i], 0.0, radius[i]);
  }

  Tessellation tz;
  tz.xlo = xlo, tz.xhi = xhi, tz.ylo = ylo, tz.yhi = yhi;
  tz.area.assign(n, 0.0);
  tz.edge.assign(n, 1);
  std::vector<std::vector<CellFace>> per(n);
  voro::voronoicell_neighbor c;
  voro::c_loop_all loop(con);
  std::vector<int> nb;
  std::vector<double> fa, nv;
  if (loop.start()) do {
      if (!con.compute_cell(c, loop)) continue;  // an empty power cell: area 0, edge
      const auto i = static_cast<std::size_t>(loop.pid());
      tz.area[i] = c.volume() / t;
      c.neighbors(nb);
      c.face_areas(fa);
      c.normals(nv);
      bool edge = false;
      for (std::size_t f = 0; f < nb.size(); ++f) {
        if (nb[f] == -3 || nb[f] == -4) {  // the walls y = ylo, y = yhi
          edge = edge || fa[f] > 0;
          continue;
        }
        if (nb[f] < 0) continue;  // the z faces
        per[i].push_back({static_cast<std::size_t>(nb[f]), nv[3 * f], nv[3 * f + 1], fa[f] / t});
      }
      tz.edge[i] = edge ? 1 : 0;
    } while (loop.inc());
  tz.first.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) tz.first[i + 1] = tz.first[i] + per[i].size();
  tz.faces.reserve(tz.first[n]);
  for (auto& v : per) tz.faces.insert(tz.faces.end(), v.begin(), v.end());
  return tz;
}

}  // namespace crumble
