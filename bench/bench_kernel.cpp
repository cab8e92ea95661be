// Google Benchmark targets for the hot loops on the standard bench system
// (docs/performance.md). Run with OMP_NUM_THREADS=1 for per-core figures.
#include <benchmark/benchmark.h>

#include "contact/pair_kernel.hpp"
#include "protocol/bench_system.hpp"

namespace {

crumble::Engine& system_for(double chi) {
  static crumble::Engine e0, e1;
  static bool made0 = false, made1 = false;
  crumble::BenchSpec s;
  s.chi = chi;
  if (chi == 0.0) {
    if (!made0) crumble::make_bench_system(e0, s), made0 = true;
    return e0;
  }
  if (!made1) crumble::make_bench_system(e1, s), made1 = true;
  return e1;
}

void per_pair(benchmark::State& st, std::size_t pairs) {
  st.counters["pairs"] = static_cast<double>(pairs);
  st.counters["ns_per_pair"] = benchmark::Counter(static_cast<double>(pairs) * static_cast<double>(st.iterations()),
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Packing the powders for the pair loop, then the pair loop alone (history not
// advanced, so that repeating it on one state stays representative).
void BM_PairForces(benchmark::State& st) {
  auto& e = system_for(static_cast<double>(st.range(0)));
  auto& cl = e.contacts_mut();
  for (auto _ : st) benchmark::DoNotOptimize(crumble::pair_forces(e.p, e.box, cl, e.cp, e.set.dt, false));
  per_pair(st, cl.size());
}
BENCHMARK(BM_PairForces)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The per-powder sums alone.
void BM_Gather(benchmark::State& st) {
  auto& e = system_for(0.0);
  for (auto _ : st) crumble::gather_forces(e.p, e.contacts());
  st.counters["particles"] = static_cast<double>(e.p.size());
}
BENCHMARK(BM_Gather)->Unit(benchmark::kMicrosecond);

// The fused force pass (pair loop + per-powder sums, no kick) on a packed state.
void BM_ForcePass(benchmark::State& st) {
  auto& e = system_for(static_cast<double>(st.range(0)));
  auto& cl = e.contacts_mut();
  crumble::pack_particles(e.p, cl);
  for (auto _ : st)
    benchmark::DoNotOptimize(crumble::pair_forces_gather(e.p, e.box, cl, e.cp, e.set.dt, false, nullptr, true));
  per_pair(st, cl.size());
}
BENCHMARK(BM_ForcePass)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Whole steps (kick + drift + rebuild check, force pass + kick).
void BM_Step(benchmark::State& st) {
  auto& e = system_for(static_cast<double>(st.range(0)));
  for (auto _ : st) e.step();
  st.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(e.p.size()) * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Step)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
