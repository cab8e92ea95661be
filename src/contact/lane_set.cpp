// Which copy of the pair loop runs (contact/pair_block.hpp): the widest lane
// set that this build compiled and this CPU supports, or the one CRUMBLE_LANES
// names.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "contact/pair_block.hpp"
#include "integrate/kick.hpp"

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

SumFn sum_fn() {
  switch (lane_set()) {
    case LaneSet::AVX512: return pick_sum_avx512();
    case LaneSet::AVX2: return pick_sum_avx2();
    default: return pick_sum_scalar();
  }
}

PassFn pass_fn(bool ahead) {
  switch (lane_set()) {
    case LaneSet::AVX512: return pick_pass_avx512(ahead);
    case LaneSet::AVX2: return pick_pass_avx2(ahead);
    default: return pick_pass_scalar(ahead);
  }
}

int lane_width(LaneSet s) { return s == LaneSet::AVX512 ? 8 : s == LaneSet::AVX2 ? 4 : 1; }

}  // namespace crumble
