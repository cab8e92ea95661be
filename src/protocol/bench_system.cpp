#include "protocol/bench_system.hpp"

#include <cmath>
#include <random>

namespace crumble {

void make_bench_system(Engine& e, const BenchSpec& s) {
  const double rho = 2.48e3;
  const double dist = s.spacing * 2.0 * s.a;
  const double dy = dist * std::sqrt(3.0) / 2.0;
  e.p = Particles{};
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> g(0.0, s.v_sigma);
  for (int r = 0; r < s.rows; ++r)
    for (int c = 0; c < s.per_row; ++c) {
      const double x = (c + 0.5 * (r % 2) + 0.25) * dist;
      const double y = (r + 0.5) * dy;
      e.p.add(x, y, s.a, g(rng), g(rng), 0.0, Group::Free, rho, static_cast<std::int64_t>(e.p.size()));
    }
  // Zero net momentum (equal masses: subtract the mean velocity).
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    mx += e.p.vx[i];
    my += e.p.vy[i];
  }
  mx /= static_cast<double>(e.p.size());
  my /= static_cast<double>(e.p.size());
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    e.p.vx[i] -= mx;
    e.p.vy[i] -= my;
  }
  e.box = Box{0.0, s.per_row * dist, 0.0, s.rows * dy, true};
  e.walls.clear();
  e.cp = ContactParams{};
  e.cp.hertz = {4.9e9, 0.23};
  e.cp.chi = s.chi;
  e.cp.eta_n = 8.0e-5;
  e.cp.eta_s = 5.0e-5;
  e.cp.mu = 0.5;
  e.set.dt = s.dt;
  e.set.skin = 0.1 * s.a;
  e.init();
}

}  // namespace crumble
