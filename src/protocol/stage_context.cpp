#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "protocol/stage.hpp"

namespace crumble {

void PositionsById::take(const Particles& p, double width) {
  x.assign(p.size(), 0.0);
  y.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<std::size_t>(p.id[i]);
    if (k >= p.size()) throw std::invalid_argument("PositionsById: powder ids must be 0 .. n - 1");
    x[k] = p.x[i];
    y[k] = p.y[i];
  }
  lx = width;
}

double StageContext::mean_diameter() const {
  return 2.0 * std::accumulate(e.p.radius.begin(), e.p.radius.end(), 0.0) / static_cast<double>(e.p.size());
}

double StageContext::sample_height() const {
  const auto& p = e.p;
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = std::min(lo, p.y[i] - p.radius[i]);
    hi = std::max(hi, p.y[i] + p.radius[i]);
  }
  return hi - lo;
}

double StageContext::strain() const {
  // boundary.split_drive: the black layer moves as the gray's negative, so the relative
  // displacement is twice the gray's.
  const double rel = (ps.flag("boundary.split_drive") ? 2.0 : 1.0) * (e.rigid.x_disp - st.x0);
  return st.height > 0 ? rel / st.height : 0.0;
}

void StageContext::pick_layers() {
  auto& p = e.p;
  if (ps.flag("boundary.mirror")) {
    // A reflection between the compression's walls (or the box).
    const double lo = e.walls.size() >= 2 ? e.walls.front().y : e.box.ylo;
    const double hi = e.walls.size() >= 2 ? e.walls.back().y : e.box.yhi;
    e.mirror_y(lo, hi);
    log.info("boundary.mirror: the sample turned upside down between y = {:.5g} and {:.5g} m", lo, hi);
  }
  const double t = ps.real("boundary.layer") * mean_diameter();
  const auto [mn, mx] = std::minmax_element(p.y.begin(), p.y.end());
  const double ylo = *mn, yhi = *mx;
  std::size_t nb = 0, ng = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] < ylo + t) {
      p.group[i] = static_cast<std::uint8_t>(Group::Fixed);
      ++nb;
    } else if (p.y[i] > yhi - t) {
      p.group[i] = static_cast<std::uint8_t>(Group::Rigid);
      ++ng;
    } else {
      continue;
    }
    p.vx[i] = p.vy[i] = p.omega[i] = 0.0;
  }
  if (ng == 0 || nb == 0 || nb + ng >= p.size())
    throw std::runtime_error(fmt::format("layer pick left {} black, {} gray, {} free powders: boundary.layer too large "
                                         "for the sample", nb, ng, p.size() - nb - ng));
  e.walls.clear();
  e.rigid = RigidLayer{};
  e.refresh_groups();
  st.layers = true;
  log.info("layers: {} black (fixed), {} gray (rigid, mass {:.4g} kg), {} free; thickness {:.4g} m", nb, ng,
           e.rigid.mass, p.size() - nb - ng, t);
}

}  // namespace crumble
