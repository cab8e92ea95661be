// Which copy of the pair loop runs (contact/pair_block.hpp): the widest lane
// set that this build compiled and this CPU supports, or the one CRUMBLE_LANES
// names.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "contact/pair_block.hpp"
#include "contact/kick.hpp"

namespace crumble {

namespace {

bool cpu_runs(LaneSet s) {
  __builtin_cpu_init();
  switch (s) {
    case LaneSet::AVX512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("fma");
    case LaneSet::AVX2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    default:
      return true;
  }
}

bool built(LaneSet s) {
  const ContactParams cp{};
  switch (s) {
    case LaneSet::AVX512:
      return pick_block_avx512(cp) != nullptr;
    case LaneSet::AVX2:
      return pick_block_avx2(cp) != nullptr;
    default:
      return pick_block_scalar(cp) != nullptr;
  }
}

LaneSet initial() {
  const auto av = available_lane_sets();
  const char* want = std::getenv("CRUMBLE_LANES");
  if (want == nullptr || *want == '\0') return av.back();
  for (const LaneSet a : av)
    if (lane_set_name(a) == want) return a;
  std::string names;
  for (const LaneSet a : av) names += (names.empty() ? "" : ", ") + lane_set_name(a);
  std::fprintf(stderr,
               "crumble: CRUMBLE_LANES=%s: this build on this CPU runs %s "
               "(scalar, avx2, avx512 in general); using %s\n",
               want, names.c_str(), lane_set_name(av.back()).c_str());
  return av.back();
}

LaneSet& current() {
  static LaneSet s = initial();
  return s;
}

}  // namespace

std::vector<LaneSet> available_lane_sets() {
  std::vector<LaneSet> v;
  for (const LaneSet s : {LaneSet::Scalar, LaneSet::AVX2, LaneSet::AVX512})
    if (built(s) && cpu_runs(s)) v.push_back(s);
  return v;
}

LaneSet lane_set() { return current(); }

void set_lane_set(LaneSet s) {
  for (const LaneSet a : available_lane_sets())
    if (a == s) {
      current() = s;
      return;
    }
  throw std::invalid_argument("lane set " + lane_set_name(s) + " is not available in this build on this CPU");
}

std::string lane_set_name(LaneSet s) {
  switch (s) {
    case LaneSet::AVX512:
      return "avx512";
    case LaneSet::AVX2:
      return "avx2";
    case LaneSet::Scalar:
      return "scalar";
    default:
      return "unknown";
  }
}

KickFn kick_fn(bool drift) {
  switch (lane_set()) {
    case LaneSet::AVX512: return pick_kick_avx512(drift);
    case LaneSet::AVX2: return pick_kick_avx2(drift);
    default: return pick_kick_scalar(drift);
  }
}

namespace {
// The lane set's own sums (one powder at a time for the scalar set).
SumFn lanes_sum_fn() {
  switch (lane_set()) {
    case LaneSet::AVX512: return pick_sum_avx512();
    case LaneSet::AVX2: return pick_sum_avx2();
    default: return pick_sum_scalar();
  }
}

// Best of 7 times of the sums of a list like a sorted packing's (16,384 powders, 0 to 6
// pairs a side, the pairs as j among the hundred powders before), in microseconds.
double time_sums(SumFn fn) {
  constexpr std::size_t n = 16384;
  static auto data = [] {
    struct D {
      std::vector<std::uint32_t> is{0}, js{0}, jp;
      std::vector<double> f, r, out;
    } d;
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::uint32_t> count(0, 6);
    for (std::size_t a = 0; a < n; ++a) d.is.push_back(d.is.back() + count(rng));
    const std::uint32_t m = d.is.back();
    for (std::size_t a = 0; a < n; ++a) {
      // A sorted list's pairs as j are pairs of powders a little before a.
      const std::uint32_t lo = d.is[a > 100 ? a - 100 : 0], hi = std::max(d.is[a], lo + 1);
      const std::uint32_t top = std::min(hi, m);
      std::uniform_int_distribution<std::uint32_t> pick(lo, top > lo ? top - 1 : lo);
      std::vector<std::uint32_t> ks(top > lo ? count(rng) : 0);
      for (auto& k : ks) k = pick(rng);
      std::sort(ks.begin(), ks.end());
      d.jp.insert(d.jp.end(), ks.begin(), ks.end());
      d.js.push_back(static_cast<std::uint32_t>(d.jp.size()));
    }
    d.f.assign(m, 1e-3);
    d.r.assign(n, 1e-4);
    d.out.assign(3 * n, 0.0);
    return d;
  }();
  const SumData g{data.is.data(), data.js.data(), data.jp.data(),  data.f.data(),
                  data.f.data(),  data.f.data(),  data.r.data(),   data.out.data(),
                  data.out.data() + n, data.out.data() + 2 * n};
  double best = 1e300;
  for (int rep = 0; rep < 8; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    fn(g, 0, n);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (rep > 0) best = std::min(best, us);  // the first one warms the caches
  }
  return best;
}

struct Sums {
  SumVariant variant;
  std::string reason;  // for the log: which, and why
};

// Both variants give the same bits, so the faster one on this CPU is picked by timing them
// (about 20 ms, once per process): gathers are fast on some CPUs (AMD Zen 5, some Xeons)
// and slow on others (a Skylake-SP Xeon: the sums one powder at a time made a 48 x 48 run
// 1.3-1.7 times faster; docs/performance.md, "Intel Xeon Skylake-SP host").
Sums initial_sums() {
  const std::string want = std::getenv("CRUMBLE_SUMS") != nullptr ? std::getenv("CRUMBLE_SUMS") : "";
  if (want == "lanes") return {SumVariant::Lanes, "lanes (CRUMBLE_SUMS)"};
  if (want == "scalar") return {SumVariant::Scalar, "scalar (CRUMBLE_SUMS)"};
  if (!want.empty())
    std::fprintf(stderr, "crumble: CRUMBLE_SUMS=%s: the sums are \"lanes\" or \"scalar\"; timing both\n",
                 want.c_str());
  if (lane_set() == LaneSet::Scalar) return {SumVariant::Scalar, "scalar (the scalar lane set)"};
  const double tl = time_sums(lanes_sum_fn()), ts = time_sums(pick_sum_scalar());
  const SumVariant v = ts < tl ? SumVariant::Scalar : SumVariant::Lanes;
  return {v, fmt::format("{} (timed on this CPU: {:.0f} us one powder at a time, {:.0f} us in lanes)",
                         sum_variant_name(v), ts, tl)};
}
Sums& current_sums() {
  static Sums s = initial_sums();
  return s;
}
}  // namespace

std::string sum_variant_reason() { return current_sums().reason; }
SumVariant sum_variant() { return current_sums().variant; }
void set_sum_variant(SumVariant v) { current_sums().variant = v; }
std::string sum_variant_name(SumVariant v) { return v == SumVariant::Scalar ? "scalar" : "lanes"; }

SumFn sum_fn() { return sum_variant() == SumVariant::Scalar ? pick_sum_scalar() : lanes_sum_fn(); }

PassFn pass_fn(bool ahead) {
  switch (lane_set()) {
    case LaneSet::AVX512: return pick_pass_avx512(ahead);
    case LaneSet::AVX2: return pick_pass_avx2(ahead);
    default: return pick_pass_scalar(ahead);
  }
}

int lane_width(LaneSet s) { return s == LaneSet::AVX512 ? 8 : s == LaneSet::AVX2 ? 4 : 1; }

}  // namespace crumble
