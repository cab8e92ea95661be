// Google Benchmark targets for the hot loops on the standard bench system
// (docs/performance.md). Run with OMP_NUM_THREADS=1 for per-core figures.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "analysis/box_count.hpp"
#include "contact/lanes.hpp"
#include "contact/pair_kernel.hpp"
#include "io/config.hpp"
#include "io/log.hpp"
#include "protocol/bench_system.hpp"
#include "protocol/experiment.hpp"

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

// The same sums on a real run's packing, whose powders have irregular numbers of pairs:
// CRUMBLE_BENCH_FROM=RUN/checkpoint_end_relax.bin (the state of that checkpoint; skipped
// without it).
void BM_GatherFrom(benchmark::State& st) {
  const char* from = std::getenv("CRUMBLE_BENCH_FROM");
  if (from == nullptr) {
    st.SkipWithError("set CRUMBLE_BENCH_FROM=RUN/checkpoint_end_relax.bin");
    return;
  }
  static crumble::Log quiet;
  static crumble::ParamSet ps;  // the experiment keeps references to both
  static crumble::Experiment* x = nullptr;
  if (x == nullptr) {
    const std::filesystem::path ck(from);
    quiet.quiet = true;
    ps = crumble::load_config((ck.parent_path() / "config.toml").string());
    x = new crumble::Experiment(
        crumble::Experiment::load(ps, ck.parent_path().string(), ck.filename().string(), quiet));
  }
  auto& e = x->engine();
  for (auto _ : st) crumble::gather_forces(e.p, e.contacts());
  st.counters["particles"] = static_cast<double>(e.p.size());
  st.counters["pairs"] = static_cast<double>(e.contacts().size());
}
BENCHMARK(BM_GatherFrom)->Unit(benchmark::kMicrosecond);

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

// Whole steps (kick + drift + rebuild check, force pass + kick), chi = first argument;
// second argument 1: with the look-ahead (one pass over the powders per step), as runs take them.
void BM_Step(benchmark::State& st) {
  auto& e = system_for(static_cast<double>(st.range(0)));
  const bool ahead = st.range(1) != 0;
  for (auto _ : st) e.step(ahead);
  e.drop_ahead();
  st.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(e.p.size()) * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Step)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond);

// One neighbour-list rebuild (wrap, spatial sort, cells, pair list with its history,
// packing) of the Delta = 3 packing system, as the real stages take it every ~100 steps.
void BM_Rebuild(benchmark::State& st) {
  static crumble::Engine e;
  static bool made = false;
  if (!made) crumble::make_packing_system(e, crumble::PackingSpec{}), made = true;
  for (auto _ : st) e.rebuild();
  st.counters["pairs"] = static_cast<double>(e.contacts().size());
}
BENCHMARK(BM_Rebuild)->Unit(benchmark::kMillisecond);

// The divider's throughput per lane with the widest lanes this build targets
// (contact/lanes.hpp): Arg 0 a square root, 1 a division, of 4,096 independent values
// in L1 of the bench's magnitudes (r^2, overlaps). The pair law needs two of each per pair
// (sqrt r^2, 1/r, sqrt d, the friction cap's division), so 2 (sqrt + div) is the
// divider's floor per pair: docs/performance.md, "The bounds that hold".
// (GCC 12 warns that the undefined pass-through operand of _mm512_sqrt_pd "may be used
// uninitialized", as in contact/pair_block.inc: it is not used.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
void BM_Divider(benchmark::State& st) {
#if defined(CRUMBLE_AVX512)
  using V = crumble::V8d;
  constexpr int w = 8;
  auto load = [](const double* p) { return V(_mm512_loadu_pd(p)); };
  auto store = [](double* p, V a) { _mm512_storeu_pd(p, a.v); };
#elif defined(CRUMBLE_AVX2)
  using V = crumble::V4d;
  constexpr int w = 4;
  auto load = [](const double* p) { return V(_mm256_loadu_pd(p)); };
  auto store = [](double* p, V a) { _mm256_storeu_pd(p, a.v); };
#else
  using V = double;
  constexpr int w = 1;
  auto load = [](const double* p) { return *p; };
  auto store = [](double* p, V a) { *p = a; };
#endif
  auto sum = [&](V a) {
    double t[w], s = 0.0;
    store(t, a);
    for (double v : t) s += v;
    return s;
  };
  constexpr int n = 4096;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = 1e-10 * (1.0 + 0.37 * std::sin(0.1 * i));  // ~ (10 um)^2
  auto pass = [&](auto op) {  // two accumulators: the adds' latency stays hidden
    V a0(0.0), a1(0.0);
    for (int i = 0; i < n; i += 2 * w) {
      a0 = a0 + op(load(&x[i]));
      a1 = a1 + op(load(&x[i + w]));
    }
    return sum(a0 + a1);
  };
  const bool div = st.range(0) == 1;
  for (auto _ : st)
    benchmark::DoNotOptimize(div ? pass([](V v) { return V(1.0) / v; })
                                 : pass([](V v) { return crumble::lane_sqrt(v); }));
  st.counters["lanes"] = w;
  st.counters["ns_per_value"] = benchmark::Counter(static_cast<double>(n) * st.iterations(),
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Divider)->Arg(0)->Arg(1);

}  // namespace

// Box counting of 40,000 touching discs filling a 200 x 200 hexagonal sample (the
// analysis every 0.01 of fracture strain does this for the crack powders).
static void BM_BoxCount(benchmark::State& st) {
  std::vector<double> x, y, r;
  const double h = std::sqrt(3.0) / 2;
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i) {
      x.push_back(i + 0.5 * (j % 2) + 0.25);
      y.push_back(0.5 + j * h);
      r.push_back(0.5);
    }
  const crumble::Domain d{0, 200, 0, 0.5 + 199 * h + 0.5};
  crumble::BoxCountOptions o;
  o.periodic_x = true;
  for (auto _ : st) benchmark::DoNotOptimize(crumble::box_count(x, y, r, d, o).fractal_dimension);
}
BENCHMARK(BM_BoxCount)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
