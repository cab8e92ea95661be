#pragma once
// The pair loop of the fast path (pair_kernel.cpp) for one block of pairs, built for
// several instruction sets: pair_block.inc is compiled once per lane width
// (pair_block_scalar.cpp, _avx2.cpp, _avx512.cpp, each in its own namespace so no
// inline function is shared between them), and the widest one the CPU runs is picked
// at run time (CRUMBLE_LANES=scalar|avx2|avx512 narrows the choice).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "contact/contact_law.hpp"
#include "neighbor/contact_list.hpp"

namespace crumble {

// What the pair loop reads and writes: the powders' packed lines and raw pointers into the
// pair list.
struct PairData {
  const PackedParticle* P;
  const std::uint32_t* I;
  const std::uint32_t* J;
  const std::int8_t* IMX;
  const std::int8_t* IMY;
  const double* KH;
  const double* PULL;
  double* DS;
  double* DMAX;
  double* FX;
  double* FY;
  double* FS;
  std::uint8_t* TOUCH;
  double lx, ly, dt;
};

using BlockFn = std::size_t (*)(const PairData&, LawConstants, std::size_t, std::size_t);

enum class LaneSet : std::uint8_t { Scalar, AVX2, AVX512 };

// The block function of each lane set for the law of cp, or nullptr when this build
// has not compiled that set (pair_block_*.cpp).
BlockFn pick_block_scalar(const ContactParams& cp);
BlockFn pick_block_avx2(const ContactParams& cp);
BlockFn pick_block_avx512(const ContactParams& cp);

// Each lane set's half kick (contact/kick.hpp), or nullptr like pick_block_*.
struct KickDrift;
using KickFn = int (*)(const KickDrift&, std::size_t, std::size_t);
KickFn pick_kick_scalar(bool drift);
KickFn pick_kick_avx2(bool drift);
KickFn pick_kick_avx512(bool drift);
// Each lane set's kick of the force pass (contact/kick.hpp), or nullptr likewise.
struct PassKick;
using PassFn = int (*)(const PassKick&, std::size_t, std::size_t);
PassFn pick_pass_scalar(bool ahead);
PassFn pick_pass_avx2(bool ahead);
PassFn pick_pass_avx512(bool ahead);

// What the per-powder force sums read and write (contact/sum_lanes.inc): the pair
// list's CSR by i (IS) and by j (JS, JP), the per-pair forces and the powders' sums.
struct SumData {
  const std::uint32_t* IS;
  const std::uint32_t* JS;
  const std::uint32_t* JP;
  const double* FX;
  const double* FY;
  const double* FS;
  const double* R;
  double* PFX;
  double* PFY;
  double* PT;
};
// Sums the forces of the powders [a0, a1), each in the same order on every lane set.
using SumFn = void (*)(const SumData&, std::size_t, std::size_t);
SumFn pick_sum_scalar();
SumFn pick_sum_avx2();
SumFn pick_sum_avx512();
SumFn sum_fn();  // the lane set's, or one powder at a time (sum_variant)

// The lane sets this build and this CPU can both run, narrowest first.
std::vector<LaneSet> available_lane_sets();
// The set the pair loop uses: the widest available, or CRUMBLE_LANES's choice if it is
// available (otherwise the widest, with a warning on stderr). set_lane_set changes it
// (tests, benchmarks); it must be available.
LaneSet lane_set();
void set_lane_set(LaneSet s);
std::string lane_set_name(LaneSet s);  // "scalar", "avx2", "avx512"
int lane_width(LaneSet s);             // pairs per vector: 1, 4, 8

// The per-powder force sums (contact/sum_lanes.inc): "lanes", the lane set's gathers, W
// powders at a time, or "scalar", one powder at a time. Both give the same bits; which is
// faster depends on the CPU's gathers, so the default is the faster of the two timed on
// this CPU at the first use, or CRUMBLE_SUMS's choice ("lanes" or "scalar").
// set_sum_variant changes it; sum_variant_reason() says which and why (for the log).
enum class SumVariant : std::uint8_t { Lanes, Scalar };
SumVariant sum_variant();
void set_sum_variant(SumVariant v);
std::string sum_variant_name(SumVariant v);  // "lanes", "scalar"
std::string sum_variant_reason();

}  // namespace crumble
