#include <omp.h>

#include <chrono>
#include <cstdio>

#include <fmt/format.h>

#include "contact/pair_block.hpp"

#include "app/commands.hpp"
#include "protocol/bench_system.hpp"

namespace crumble {

int bench_command(const BenchOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  if (o.system == "lattice" && o.rows % 2 != 0) {
    fmt::print(stderr, "error: --rows must be even for a periodic hexagonal lattice (got {})\n", o.rows);
    return 2;
  }
  const bool packing = o.system == "packing";
  const double chi = o.chi >= 0 ? o.chi : (packing ? PackingSpec{}.chi : BenchSpec{}.chi);
  const long warmup = o.warmup >= 0 ? o.warmup : (packing ? 5000 : 100);
  Engine e;
  if (packing) {
    PackingSpec s;
    s.per_row = o.per_row;
    s.rows = o.rows;
    s.delta = o.delta;
    s.chi = chi;
    s.seed = o.seed;
    make_packing_system(e, s);
  } else {
    BenchSpec s;
    s.chi = chi;
    s.per_row = o.per_row;
    s.rows = o.rows;
    make_bench_system(e, s);
  }
  e.run(warmup);
  const auto r0 = e.rebuilds;
  const auto t0 = std::chrono::steady_clock::now();
  e.run(o.steps);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(e.p.size());
  const double pss = n * static_cast<double>(o.steps) / sec;
  const int threads = omp_get_max_threads();
  if (o.json) {
    fmt::print(
        "{{\"system\": \"{}\", \"particles\": {}, \"steps\": {}, \"threads\": {}, \"chi\": {}, \"seconds\": {:.6g}, "
        "\"ms_per_step\": {:.6g}, \"particle_steps_per_second\": {:.6g}, \"contacts\": {}, \"pairs_listed\": {}, "
        "\"rebuilds\": {}, \"lanes\": \"{}\"}}\n",
        o.system, e.p.size(), o.steps, threads, chi, sec, 1e3 * sec / o.steps, pss, e.touching, e.contacts().size(),
        e.rebuilds - r0, lane_set_name(lane_set()));
  } else {
    fmt::print("crumble bench ({}): {} powders, {} steps, chi = {}%, {} thread(s), pair loop with {} lanes\n", o.system,
               e.p.size(), o.steps, chi, threads, lane_set_name(lane_set()));
    fmt::print("  {:.4g} s, {:.4g} ms/step, {:.4g} M particle-steps/s\n", sec, 1e3 * sec / o.steps, pss / 1e6);
    fmt::print("  contacts {} (listed pairs {}), list rebuilds {}\n", e.touching, e.contacts().size(), e.rebuilds - r0);
  }
  return 0;
}

}  // namespace crumble
