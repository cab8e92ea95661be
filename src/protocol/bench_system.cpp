#include "protocol/bench_system.hpp"

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "io/config.hpp"
#include "io/log.hpp"
#include "protocol/sample.hpp"
#include "protocol/setup.hpp"
#include "protocol/stage.hpp"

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

void make_packing_system(Engine& e, const PackingSpec& s) {
  // The run defaults (material, contact law, time step, layers, the fracture stage's V_e
  // and P_1), with the bench's size, Delta, chi and seed.
  const ParamSet ps = parse_config(fmt::format("[sample]\nnx = {}\nny = {}\ndelta = {}\nseed = {}\nlattice = \"hex\"\n"
                                               "[contact]\nchi = {}\n[[stage]]\ntype = \"fracture\"\n",
                                               s.per_row, s.rows, s.delta, s.seed, s.chi),
                                   "bench packing", ".");
  SampleSpec ss = sample_spec(ps);
  ss.jitter = 0.0;
  Sample smp = make_sample(ss);  // radii as a run draws them; positions replaced below
  double mean_d = 0.0;
  for (const double a : smp.p.radius) mean_d += 2.0 * a;
  mean_d /= static_cast<double>(smp.p.size());
  const double pitch = s.pitch * mean_d, row = 0.5 * std::sqrt(3.0) * pitch;
  for (std::size_t n = 0; n < smp.p.size(); ++n) {
    const int r = static_cast<int>(n) / s.per_row, c = static_cast<int>(n) % s.per_row;
    smp.p.x[n] = (c + 0.5 + (r % 2 ? 0.5 : 0.0)) * pitch;
    smp.p.y[n] = 0.5 * pitch + r * row;
  }
  e.p = std::move(smp.p);
  e.box = Box{0.0, s.per_row * pitch, 0.0, (s.rows - 1) * row + pitch, false};
  e.walls.clear();
  e.cp = contact_params(ps);
  choose_time_step(e, ps);
  e.init();
  ExperimentState st;
  Log quiet;
  quiet.quiet = true;
  StageContext x{e, st, ps, quiet};
  x.pick_layers();
  const StageConfig& fr = ps.stages.front();
  e.rigid.pressure = fr.real("pressure");
  e.rigid.free_y = true;
  e.rigid.vx = fr.real("velocity");
}

}  // namespace crumble
