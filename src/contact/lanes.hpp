#pragma once
// The few operations the contact law needs, for one value (double, bool) and, when the
// compiler targets AVX-512, for 8 values at once (V8d, M8), or with AVX2 and FMA only
// (x86-64-v3), for 4 (V4d, M4). The law in contact_law.hpp
// is written once against these, so the scalar reference and the SIMD pair loop run the
// same formulas. Every V8d operation is the IEEE operation lane by lane (no
// approximations): a lane gives the same bits as the scalar code would, up to the
// compiler's choice of fused multiply-adds.
#include <cmath>

// The widest lanes the compiler targets; a copy of the pair loop (contact/pair_block.inc)
// asks for one set with CRUMBLE_KERNEL_ISA (0 none, 1 AVX2, 2 AVX-512).
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__) && defined(__AVX512DQ__) && \
    (!defined(CRUMBLE_KERNEL_ISA) || CRUMBLE_KERNEL_ISA == 2)
#define CRUMBLE_AVX512 1
#include <immintrin.h>
#elif defined(__AVX2__) && defined(__FMA__) && (!defined(CRUMBLE_KERNEL_ISA) || CRUMBLE_KERNEL_ISA == 1)
#define CRUMBLE_AVX2 1
#include <immintrin.h>
#endif

namespace crumble {

inline double lane_sqrt(double x) { return std::sqrt(x); }
inline double lane_abs(double x) { return std::fabs(x); }
inline double lane_copysign(double mag, double sgn) { return std::copysign(mag, sgn); }
inline double select(bool m, double a, double b) { return m ? a : b; }
inline bool any(bool m) { return m; }

#ifdef CRUMBLE_AVX512

struct M8 {
  __mmask8 m;
  M8 operator!() const { return {static_cast<__mmask8>(~m)}; }
  M8 operator&(M8 o) const { return {static_cast<__mmask8>(m & o.m)}; }
  M8 operator|(M8 o) const { return {static_cast<__mmask8>(m | o.m)}; }
};
inline bool any(M8 m) { return m.m != 0; }

struct V8d {
  __m512d v;
  V8d() = default;
  V8d(__m512d x) : v(x) {}
  V8d(double x) : v(_mm512_set1_pd(x)) {}
};

inline V8d operator+(V8d a, V8d b) { return _mm512_add_pd(a.v, b.v); }
inline V8d operator-(V8d a, V8d b) { return _mm512_sub_pd(a.v, b.v); }
inline V8d operator*(V8d a, V8d b) { return _mm512_mul_pd(a.v, b.v); }
inline V8d operator/(V8d a, V8d b) { return _mm512_div_pd(a.v, b.v); }
inline V8d operator+(double a, V8d b) { return V8d(a) + b; }
inline V8d operator-(double a, V8d b) { return V8d(a) - b; }
inline V8d operator*(double a, V8d b) { return V8d(a) * b; }
inline V8d operator+(V8d a, double b) { return a + V8d(b); }
inline V8d operator-(V8d a, double b) { return a - V8d(b); }
inline V8d operator*(V8d a, double b) { return a * V8d(b); }
inline V8d operator-(V8d a) { return _mm512_xor_pd(a.v, _mm512_set1_pd(-0.0)); }

// Ordered, non-signalling comparisons: false for NaN lanes, as the scalar operators.
inline M8 operator<(V8d a, V8d b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline M8 operator>(V8d a, V8d b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline M8 operator<=(V8d a, V8d b) { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)}; }
inline M8 operator<(V8d a, double b) { return a < V8d(b); }
inline M8 operator>(V8d a, double b) { return a > V8d(b); }
inline M8 operator<=(V8d a, double b) { return a <= V8d(b); }

inline V8d select(M8 m, V8d a, V8d b) { return _mm512_mask_blend_pd(m.m, b.v, a.v); }
inline V8d lane_sqrt(V8d x) { return _mm512_sqrt_pd(x.v); }
inline V8d lane_abs(V8d x) { return _mm512_andnot_pd(_mm512_set1_pd(-0.0), x.v); }
inline V8d lane_copysign(V8d mag, V8d sgn) {
  const __m512d s = _mm512_set1_pd(-0.0);
  return _mm512_or_pd(_mm512_andnot_pd(s, mag.v), _mm512_and_pd(s, sgn.v));
}

#endif

#ifdef CRUMBLE_AVX2

// A lane mask as AVX compares give it: all bits set or none, per 64-bit lane.
struct M4 {
  __m256d m;
  M4 operator!() const { return {_mm256_xor_pd(m, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)))}; }
  M4 operator&(M4 o) const { return {_mm256_and_pd(m, o.m)}; }
  M4 operator|(M4 o) const { return {_mm256_or_pd(m, o.m)}; }
  unsigned bits() const { return static_cast<unsigned>(_mm256_movemask_pd(m)); }
};
inline bool any(M4 m) { return m.bits() != 0; }

struct V4d {
  __m256d v;
  V4d() = default;
  V4d(__m256d x) : v(x) {}
  V4d(double x) : v(_mm256_set1_pd(x)) {}
};

inline V4d operator+(V4d a, V4d b) { return _mm256_add_pd(a.v, b.v); }
inline V4d operator-(V4d a, V4d b) { return _mm256_sub_pd(a.v, b.v); }
inline V4d operator*(V4d a, V4d b) { return _mm256_mul_pd(a.v, b.v); }
inline V4d operator/(V4d a, V4d b) { return _mm256_div_pd(a.v, b.v); }
inline V4d operator+(double a, V4d b) { return V4d(a) + b; }
inline V4d operator-(double a, V4d b) { return V4d(a) - b; }
inline V4d operator*(double a, V4d b) { return V4d(a) * b; }
inline V4d operator+(V4d a, double b) { return a + V4d(b); }
inline V4d operator-(V4d a, double b) { return a - V4d(b); }
inline V4d operator*(V4d a, double b) { return a * V4d(b); }
inline V4d operator-(V4d a) { return _mm256_xor_pd(a.v, _mm256_set1_pd(-0.0)); }

// Ordered, non-signalling comparisons: false for NaN lanes, as the scalar operators.
inline M4 operator<(V4d a, V4d b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
inline M4 operator>(V4d a, V4d b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
inline M4 operator<=(V4d a, V4d b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)}; }
inline M4 operator<(V4d a, double b) { return a < V4d(b); }
inline M4 operator>(V4d a, double b) { return a > V4d(b); }
inline M4 operator<=(V4d a, double b) { return a <= V4d(b); }

inline V4d select(M4 m, V4d a, V4d b) { return _mm256_blendv_pd(b.v, a.v, m.m); }
inline V4d lane_sqrt(V4d x) { return _mm256_sqrt_pd(x.v); }
inline V4d lane_abs(V4d x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x.v); }
inline V4d lane_copysign(V4d mag, V4d sgn) {
  const __m256d s = _mm256_set1_pd(-0.0);
  return _mm256_or_pd(_mm256_andnot_pd(s, mag.v), _mm256_and_pd(s, sgn.v));
}

#endif

}  // namespace crumble
