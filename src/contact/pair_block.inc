// The pair loop for one lane set; included by pair_block_scalar.cpp, _avx2.cpp and
// _avx512.cpp, which define CRUMBLE_KERNEL_ISA (0, 1, 2: contact/lanes.hpp turns on the
// matching lanes if the compiler targets them) and CRUMBLE_ISA_NS (the namespace that
// keeps each copy's inline functions apart).
#include <algorithm>
#include <cmath>

#include "contact/pair_block.hpp"
#include "contact/kick.hpp"

// GCC 12 warns that the undefined pass-through operand of the AVX-512 shuffle intrinsics
// "may be used uninitialized" (it is not used: no mask).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#if (CRUMBLE_KERNEL_ISA == 2 && defined(CRUMBLE_AVX512)) || (CRUMBLE_KERNEL_ISA == 1 && defined(CRUMBLE_AVX2)) || \
    CRUMBLE_KERNEL_ISA == 0
#define CRUMBLE_KERNEL_BUILT 1
#endif

namespace crumble {
namespace CRUMBLE_ISA_NS {
namespace {

#if defined(CRUMBLE_AVX512)

// Loads the packed lines of powders idx[0..8) and transposes them into one vector per
// field: 8 loads and 22 shuffles instead of 6 gathers of 8 doubles, which cost about
// four times as much here. (w: omega too, for the force pass's kick.)
[[gnu::always_inline]] inline void load_packed(const PackedParticle* __restrict P, const std::uint32_t* idx,
                                               V8d& x, V8d& y, V8d& vx, V8d& vy, V8d& wr, V8d& r,
                                               V8d* w = nullptr) {
  const __m512d r0 = _mm512_load_pd(&P[idx[0]].x), r1 = _mm512_load_pd(&P[idx[1]].x);
  const __m512d r2 = _mm512_load_pd(&P[idx[2]].x), r3 = _mm512_load_pd(&P[idx[3]].x);
  const __m512d r4 = _mm512_load_pd(&P[idx[4]].x), r5 = _mm512_load_pd(&P[idx[5]].x);
  const __m512d r6 = _mm512_load_pd(&P[idx[6]].x), r7 = _mm512_load_pd(&P[idx[7]].x);
  // t: 128-bit chunks (row 2m, row 2m+1) of fields (0,2,4,6) [lo] or (1,3,5,7) [hi].
  const __m512d t0 = _mm512_unpacklo_pd(r0, r1), t1 = _mm512_unpackhi_pd(r0, r1);
  const __m512d t2 = _mm512_unpacklo_pd(r2, r3), t3 = _mm512_unpackhi_pd(r2, r3);
  const __m512d t4 = _mm512_unpacklo_pd(r4, r5), t5 = _mm512_unpackhi_pd(r4, r5);
  const __m512d t6 = _mm512_unpacklo_pd(r6, r7), t7 = _mm512_unpackhi_pd(r6, r7);
  // u: rows 0-3 or 4-7 of fields (0,4), (2,6), (1,5), (3,7).
  const __m512d u0 = _mm512_shuffle_f64x2(t0, t2, 0x88), u1 = _mm512_shuffle_f64x2(t0, t2, 0xdd);
  const __m512d u2 = _mm512_shuffle_f64x2(t1, t3, 0x88), u3 = _mm512_shuffle_f64x2(t1, t3, 0xdd);
  const __m512d u4 = _mm512_shuffle_f64x2(t4, t6, 0x88), u5 = _mm512_shuffle_f64x2(t4, t6, 0xdd);
  const __m512d u6 = _mm512_shuffle_f64x2(t5, t7, 0x88), u7 = _mm512_shuffle_f64x2(t5, t7, 0xdd);
  x = _mm512_shuffle_f64x2(u0, u4, 0x88);
  wr = _mm512_shuffle_f64x2(u0, u4, 0xdd);
  vx = _mm512_shuffle_f64x2(u1, u5, 0x88);
  y = _mm512_shuffle_f64x2(u2, u6, 0x88);
  r = _mm512_shuffle_f64x2(u2, u6, 0xdd);
  vy = _mm512_shuffle_f64x2(u3, u7, 0x88);
  if (w != nullptr) *w = _mm512_shuffle_f64x2(u1, u5, 0xdd);
}

// Loads and stores of W pairs from k on: plain when Full, masked to the first nv lanes
// otherwise. Only the memory access differs, never the arithmetic.
using VD = V8d;
using MK = M8;
constexpr std::size_t W = 8;
inline unsigned lane_count(M8 t) { return static_cast<unsigned>(__builtin_popcount(t.m)); }

template <bool Full>
struct Lanes {
  std::size_t k;
  __mmask8 m;
  static Lanes at(std::size_t k, std::size_t nv = W) { return {k, static_cast<__mmask8>((1u << nv) - 1u)}; }
  M8 valid() const { return {m}; }
  V8d load(const double* p) const {
    if constexpr (Full) return _mm512_loadu_pd(p + k);
    return _mm512_maskz_loadu_pd(m, p + k);
  }
  V8d load_image(const std::int8_t* p) const {
    __m128i b;
    if constexpr (Full) {
      b = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p + k));
    } else {
      b = _mm_maskz_loadu_epi8(m, p + k);
    }
    return _mm512_cvtepi32_pd(_mm256_cvtepi8_epi32(b));
  }
  void store(double* p, V8d v) const {
    if constexpr (Full) {
      _mm512_storeu_pd(p + k, v.v);
    } else {
      _mm512_mask_storeu_pd(p + k, m, v.v);
    }
  }
  void store_mask(std::uint8_t* p, M8 t) const {
    const __m128i t8 = _mm_maskz_mov_epi8(t.m, _mm_set1_epi8(1));
    if constexpr (Full) {
      _mm_storel_epi64(reinterpret_cast<__m128i*>(p + k), t8);
    } else {
      _mm_mask_storeu_epi8(p + k, m, t8);
    }
  }
};

#elif defined(CRUMBLE_AVX2)

// Loads the packed lines of powders idx[0..4) as two halves each, (x, y, vx, vy) and
// (wr, r, w, -), and transposes them into one vector per field (4x4 and 4x2 transposes;
// w: omega too, for the force pass's kick).
[[gnu::always_inline]] inline void load_packed(const PackedParticle* __restrict P, const std::uint32_t* idx,
                                               V4d& x, V4d& y, V4d& vx, V4d& vy, V4d& wr, V4d& r,
                                               V4d* w = nullptr) {
  const __m256d a0 = _mm256_load_pd(&P[idx[0]].x), a1 = _mm256_load_pd(&P[idx[1]].x);
  const __m256d a2 = _mm256_load_pd(&P[idx[2]].x), a3 = _mm256_load_pd(&P[idx[3]].x);
  const __m256d b0 = _mm256_load_pd(&P[idx[0]].x + 4), b1 = _mm256_load_pd(&P[idx[1]].x + 4);
  const __m256d b2 = _mm256_load_pd(&P[idx[2]].x + 4), b3 = _mm256_load_pd(&P[idx[3]].x + 4);
  // t: (row 2m field f, row 2m+1 field f) for f = 0, 2 [lo] or 1, 3 [hi].
  const __m256d t0 = _mm256_unpacklo_pd(a0, a1), t1 = _mm256_unpackhi_pd(a0, a1);
  const __m256d t2 = _mm256_unpacklo_pd(a2, a3), t3 = _mm256_unpackhi_pd(a2, a3);
  x = _mm256_permute2f128_pd(t0, t2, 0x20);
  vx = _mm256_permute2f128_pd(t0, t2, 0x31);
  y = _mm256_permute2f128_pd(t1, t3, 0x20);
  vy = _mm256_permute2f128_pd(t1, t3, 0x31);
  const __m256d u0 = _mm256_unpacklo_pd(b0, b1), u1 = _mm256_unpackhi_pd(b0, b1);
  const __m256d u2 = _mm256_unpacklo_pd(b2, b3), u3 = _mm256_unpackhi_pd(b2, b3);
  wr = _mm256_permute2f128_pd(u0, u2, 0x20);
  r = _mm256_permute2f128_pd(u1, u3, 0x20);
  if (w != nullptr) *w = _mm256_permute2f128_pd(u0, u2, 0x31);
}

using VD = V4d;
using MK = M4;
constexpr std::size_t W = 4;
inline unsigned lane_count(M4 t) { return static_cast<unsigned>(__builtin_popcount(t.bits())); }

template <bool Full>
struct Lanes {
  std::size_t k, nv;
  __m256i m;  // lanes < nv: all bits set
  static Lanes at(std::size_t k, std::size_t nv = W) {
    return {k, nv, _mm256_cmpgt_epi64(_mm256_set1_epi64x(static_cast<long long>(nv)), _mm256_set_epi64x(3, 2, 1, 0))};
  }
  M4 valid() const { return {_mm256_castsi256_pd(m)}; }
  V4d load(const double* p) const {
    if constexpr (Full) return _mm256_loadu_pd(p + k);
    return _mm256_maskload_pd(p + k, m);
  }
  V4d load_image(const std::int8_t* p) const {
    std::int8_t b[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < (Full ? W : nv); ++i) b[i] = p[k + i];
    int w;
    __builtin_memcpy(&w, b, 4);
    return _mm256_cvtepi32_pd(_mm_cvtepi8_epi32(_mm_cvtsi32_si128(w)));
  }
  void store(double* p, V4d v) const {
    if constexpr (Full) {
      _mm256_storeu_pd(p + k, v.v);
    } else {
      _mm256_maskstore_pd(p + k, m, v.v);
    }
  }
  void store_mask(std::uint8_t* p, M4 t) const {
    const unsigned bits = t.bits();
    for (std::size_t i = 0; i < (Full ? W : nv); ++i) p[k + i] = static_cast<std::uint8_t>((bits >> i) & 1u);
  }
};

#endif

#if defined(CRUMBLE_AVX512) || defined(CRUMBLE_AVX2)

// The first two stages of W pairs: positions to distance (one square root), then
// distance to normal, overlap and relative velocities (a division, a square root).
struct Distance {
  MK touch;
  VD dx, dy, r, sa, dvx, dvy, wr;
};

struct Geometry {
  MK touch;
  VD nx, ny, d, sd, ddot, vt;
};

template <bool Full>
[[gnu::always_inline]] inline Distance distance(const PairData& q, const Lanes<Full>& l, const std::uint32_t* ip,
                                                const std::uint32_t* jp) {
  VD xa, ya, vxa, vya, wra, ra, xb, yb, vxb, vyb, wrb, rb;
  load_packed(q.P, ip, xa, ya, vxa, vya, wra, ra);
  load_packed(q.P, jp, xb, yb, vxb, vyb, wrb, rb);
  Distance s;
  s.dx = xb + l.load_image(q.IMX) * q.lx - xa;
  s.dy = yb + l.load_image(q.IMY) * q.ly - ya;
  const VD r2 = s.dx * s.dx + s.dy * s.dy;
  s.sa = ra + rb;
  if constexpr (Full) {
    s.touch = r2 < s.sa * s.sa;
  } else {
    s.touch = (r2 < s.sa * s.sa) & l.valid();
  }
  s.r = lane_sqrt(r2);
  s.dvx = vxb - vxa;
  s.dvy = vyb - vya;
  s.wr = wra + wrb;
  return s;
}

[[gnu::always_inline]] inline Geometry geometry(const Distance& s) {
  const VD inv_r = VD(1.0) / s.r;
  Geometry g;
  g.touch = s.touch;
  g.nx = s.dx * inv_r;
  g.ny = s.dy * inv_r;
  g.d = select(s.touch, s.sa - s.r, VD(0.0));
  g.sd = lane_sqrt(g.d);
  g.ddot = -(s.dvx * g.nx + s.dvy * g.ny);
  g.vt = (s.dvy * g.nx - s.dvx * g.ny) - s.wr;
  return g;
}

// Second stage: the law, history and outputs. Returns the number of touching lanes.
template <class Adh, BranchRule B, FrictionCap C, bool Full>
[[gnu::always_inline]] inline unsigned law(const PairData& q, const LawConstants& c, const Lanes<Full>& l,
                                           const Geometry& g) {
  constexpr bool uses_pull = Adh::enabled || C == FrictionCap::Shifted;
  const VD zero(0.0);
  VD ds = l.load(q.DS);
  VD dmax = zero;
  if constexpr (B == BranchRule::Unloading) dmax = l.load(q.DMAX);
  const VD pull = uses_pull ? l.load(q.PULL) : zero;
  VD fn, fs;
  ContactLaw<Adh>::template eval_v<B, C>(c, l.load(q.KH), pull, g.d, g.sd, g.ddot, g.vt, q.dt, ds, dmax, fn, fs);
  fn = select(g.touch, fn, zero);
  fs = select(g.touch, fs, zero);
  l.store(q.DS, select(g.touch, ds, zero));
  if constexpr (B == BranchRule::Unloading) l.store(q.DMAX, select(g.touch, dmax, zero));
  l.store(q.FX, -fn * g.nx - fs * g.ny);
  l.store(q.FY, -fn * g.ny + fs * g.nx);
  l.store(q.FS, fs);
  l.store_mask(q.TOUCH, g.touch);
  return lane_count(g.touch);
}

// The pair loop over [k0, k1), W pairs per step, software-pipelined in three stages:
// each step issues the distances of pairs k+2W.., the geometry of k+W.. and the law of
// k.., so that their long sqrt/div chains overlap. The last, partial group runs the same
// arithmetic with masked loads and stores, so every pair gets the same result wherever
// the block boundaries fall.
template <class Adh, BranchRule B, FrictionCap C>
std::size_t pair_block(const PairData& qref, const LawConstants c, std::size_t k0, std::size_t k1) {
  const PairData q = qref;  // a local copy: the stores below cannot alias it
  using L = Lanes<true>;
  std::size_t count = 0;
  std::size_t k = k0;
  auto run_law = [&](const L& l, const Geometry& g) { count += law<Adh, B, C>(q, c, l, g); };
  if (k + 2 * W <= k1) {
    Geometry g = geometry(distance(q, L::at(k), q.I + k, q.J + k));
    Distance s = distance(q, L::at(k + W), q.I + k + W, q.J + k + W);
    for (; k + 3 * W <= k1; k += W) {
      const Distance sn = distance(q, L::at(k + 2 * W), q.I + k + 2 * W, q.J + k + 2 * W);
      const Geometry gn = geometry(s);
      run_law(L::at(k), g);
      g = gn;
      s = sn;
    }
    run_law(L::at(k), g);
    run_law(L::at(k + W), geometry(s));
    k += 2 * W;
  }
  for (; k + W <= k1; k += W) run_law(L::at(k), geometry(distance(q, L::at(k), q.I + k, q.J + k)));
  if (k < k1) {
    const std::size_t nv = k1 - k;
    std::uint32_t ti[W], tj[W];
    for (std::size_t i = 0; i < W; ++i) {  // pad with the first pair: every line loaded is a real powder
      ti[i] = q.I[k + (i < nv ? i : 0)];
      tj[i] = q.J[k + (i < nv ? i : 0)];
    }
    const auto l = Lanes<false>::at(k, nv);
    count += law<Adh, B, C>(q, c, l, geometry(distance(q, l, ti, tj)));
  }
  return count;
}

#elif CRUMBLE_KERNEL_ISA == 0  // no SIMD lanes: the same law one pair at a time

// Not auto-vectorized: a vector body with a scalar remainder could round a pair
// differently depending on where the block (hence the thread) boundaries fall.
template <class Adh, BranchRule B, FrictionCap C>
[[gnu::optimize("no-tree-vectorize")]] std::size_t pair_block(const PairData& q, const LawConstants c,
                                                              std::size_t k0, std::size_t k1) {
  const PackedParticle* __restrict P = q.P;
  const std::uint32_t* __restrict I = q.I;
  const std::uint32_t* __restrict J = q.J;
  const std::int8_t* __restrict IMX = q.IMX;
  const std::int8_t* __restrict IMY = q.IMY;
  const double* __restrict KH = q.KH;
  const double* __restrict PULL = q.PULL;
  double* __restrict DS = q.DS;
  double* __restrict DMAX = q.DMAX;
  double* __restrict FX = q.FX;
  double* __restrict FY = q.FY;
  double* __restrict FS = q.FS;
  std::uint8_t* __restrict TOUCH = q.TOUCH;
  const double lx = q.lx, ly = q.ly, dt = q.dt;
  std::size_t count = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    const PackedParticle& pa = P[I[k]];
    const PackedParticle& pb = P[J[k]];
    const double dx = pb.x + IMX[k] * lx - pa.x;
    const double dy = pb.y + IMY[k] * ly - pa.y;
    const double r2 = dx * dx + dy * dy;
    const double sa = pa.r + pb.r;
    const bool touch = r2 < sa * sa;
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    const double dvx = pb.vx - pa.vx, dvy = pb.vy - pa.vy;
    const double wra = pa.w * pa.r, wrb = pb.w * pb.r;
    const double d = touch ? sa - r : 0.0;
    const double ddot = -(dvx * nx + dvy * ny);
    const double vt = (dvy * nx - dvx * ny) - (wra + wrb);
    double ds = DS[k];
    double dmax = B == BranchRule::Unloading ? DMAX[k] : 0.0;
    double fn, fs;
    ContactLaw<Adh>::template eval_v<B, C>(c, KH[k], PULL[k], d, std::sqrt(d), ddot, vt, dt, ds, dmax, fn, fs);
    fn = touch ? fn : 0.0;
    fs = touch ? fs : 0.0;
    DS[k] = touch ? ds : 0.0;
    if constexpr (B == BranchRule::Unloading) DMAX[k] = touch ? dmax : 0.0;
    FX[k] = -fn * nx - fs * ny;
    FY[k] = -fn * ny + fs * nx;
    FS[k] = fs;
    TOUCH[k] = touch;
    count += touch ? 1 : 0;
  }
  return count;
}

#endif

}  // namespace

#ifdef CRUMBLE_KERNEL_BUILT
namespace {
#include "contact/kick_lanes.inc"
#include "contact/sum_lanes.inc"
}  // namespace

template <class Adh>
BlockFn pick(const ContactParams& cp) {
  return dispatch_law(cp, []<BranchRule B, FrictionCap C>() -> BlockFn { return &pair_block<Adh, B, C>; });
}
#endif

}  // namespace CRUMBLE_ISA_NS

KickFn CRUMBLE_PICK_KICK_NAME(bool drift) {
#ifdef CRUMBLE_KERNEL_BUILT
  return drift ? &CRUMBLE_ISA_NS::kick_lanes<true> : &CRUMBLE_ISA_NS::kick_lanes<false>;
#else
  (void)drift;
  return nullptr;
#endif
}

SumFn CRUMBLE_PICK_SUM_NAME() {
#ifdef CRUMBLE_KERNEL_BUILT
  return &CRUMBLE_ISA_NS::sum_lanes;
#else
  return nullptr;
#endif
}

PassFn CRUMBLE_PICK_PASS_NAME(bool ahead) {
#ifdef CRUMBLE_KERNEL_BUILT
  return ahead ? &CRUMBLE_ISA_NS::pass_lanes<true> : &CRUMBLE_ISA_NS::pass_lanes<false>;
#else
  (void)ahead;
  return nullptr;
#endif
}

BlockFn CRUMBLE_PICK_NAME(const ContactParams& cp) {
#ifdef CRUMBLE_KERNEL_BUILT
  return cp.chi > 0.0 ? CRUMBLE_ISA_NS::pick<PaperAdhesion>(cp) : CRUMBLE_ISA_NS::pick<NoAdhesion>(cp);
#else
  (void)cp;
  return nullptr;
#endif
}

}  // namespace crumble
