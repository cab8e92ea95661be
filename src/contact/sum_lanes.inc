// The per-powder force sums (contact/pair_block.hpp, SumData) for one lane set: included
// by contact/pair_block.inc inside its lane set's namespace. Each powder's sum is its
// pairs as i in pair order, then its pairs as j in pair order, one addition at a time,
// whatever the lanes: W powders side by side, slot s of each in lane u by a masked
// gather, and a lane whose powder has fewer pairs adds +0.0, which changes no sum (a sum
// that starts at +0.0 is never -0.0). So every lane set gives the same bits, and the
// irregular pair counts of a real packing cost no branch per powder.

// One powder at a time (the scalar set, and the others' tails).
[[gnu::always_inline]] inline void sum_one(const SumData& g, std::size_t a) {
  double sx = 0.0, sy = 0.0, ts = 0.0;
  for (std::uint32_t k = g.IS[a]; k < g.IS[a + 1]; ++k) {
    sx += g.FX[k];
    sy += g.FY[k];
    ts += g.FS[k];
  }
  for (std::uint32_t n = g.JS[a]; n < g.JS[a + 1]; ++n) {
    const std::uint32_t k = g.JP[n];
    sx -= g.FX[k];
    sy -= g.FY[k];
    ts += g.FS[k];
  }
  g.PFX[a] = sx;
  g.PFY[a] = sy;
  g.PT[a] = g.R[a] * ts;  // torque a_i f_s (MODEL.md "Tangential force")
}

#if defined(CRUMBLE_AVX512)

[[gnu::optimize("no-tree-vectorize")]] void sum_lanes(const SumData& gref, std::size_t a0, std::size_t a1) {
  const SumData g = gref;  // a local copy: the stores below cannot alias it
  auto ld32 = [](const std::uint32_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); };
  const __m512d zero = _mm512_setzero_pd();
  std::size_t a = a0;
  for (; a + 8 <= a1; a += 8) {
    const __m256i is0 = ld32(g.IS + a), js0 = ld32(g.JS + a);
    const __m256i ci = _mm256_sub_epi32(ld32(g.IS + a + 1), is0), cj = _mm256_sub_epi32(ld32(g.JS + a + 1), js0);
    __m512d sx = zero, sy = zero, ts = zero;
    for (int s = 0;; ++s) {  // slot s of the pairs as i
      const __m256i sv = _mm256_set1_epi32(s);
      const __mmask8 m = _mm256_cmpgt_epi32_mask(ci, sv);
      if (m == 0) break;
      const __m256i k = _mm256_add_epi32(is0, sv);
      sx = _mm512_add_pd(sx, _mm512_mask_i32gather_pd(zero, m, k, g.FX, 8));
      sy = _mm512_add_pd(sy, _mm512_mask_i32gather_pd(zero, m, k, g.FY, 8));
      ts = _mm512_add_pd(ts, _mm512_mask_i32gather_pd(zero, m, k, g.FS, 8));
    }
    for (int s = 0;; ++s) {  // slot s of the pairs as j
      const __m256i sv = _mm256_set1_epi32(s);
      const __mmask8 m = _mm256_cmpgt_epi32_mask(cj, sv);
      if (m == 0) break;
      const __m256i k =
          _mm256_mmask_i32gather_epi32(_mm256_setzero_si256(), m, _mm256_add_epi32(js0, sv), g.JP, 4);
      sx = _mm512_sub_pd(sx, _mm512_mask_i32gather_pd(zero, m, k, g.FX, 8));
      sy = _mm512_sub_pd(sy, _mm512_mask_i32gather_pd(zero, m, k, g.FY, 8));
      ts = _mm512_add_pd(ts, _mm512_mask_i32gather_pd(zero, m, k, g.FS, 8));
    }
    _mm512_storeu_pd(g.PFX + a, sx);
    _mm512_storeu_pd(g.PFY + a, sy);
    _mm512_storeu_pd(g.PT + a, _mm512_mul_pd(_mm512_loadu_pd(g.R + a), ts));
  }
  for (; a < a1; ++a) sum_one(g, a);
}

#elif defined(CRUMBLE_AVX2)

[[gnu::optimize("no-tree-vectorize")]] void sum_lanes(const SumData& gref, std::size_t a0, std::size_t a1) {
  const SumData g = gref;  // a local copy: the stores below cannot alias it
  auto ld32 = [](const std::uint32_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
  const __m256d zero = _mm256_setzero_pd();
  std::size_t a = a0;
  for (; a + 4 <= a1; a += 4) {
    const __m128i is0 = ld32(g.IS + a), js0 = ld32(g.JS + a);
    const __m128i ci = _mm_sub_epi32(ld32(g.IS + a + 1), is0), cj = _mm_sub_epi32(ld32(g.JS + a + 1), js0);
    __m256d sx = zero, sy = zero, ts = zero;
    for (int s = 0;; ++s) {
      const __m128i sv = _mm_set1_epi32(s);
      const __m128i m32 = _mm_cmpgt_epi32(ci, sv);
      if (_mm_movemask_epi8(m32) == 0) break;
      const __m256d m = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(m32));
      const __m128i k = _mm_add_epi32(is0, sv);
      sx = _mm256_add_pd(sx, _mm256_mask_i32gather_pd(zero, g.FX, k, m, 8));
      sy = _mm256_add_pd(sy, _mm256_mask_i32gather_pd(zero, g.FY, k, m, 8));
      ts = _mm256_add_pd(ts, _mm256_mask_i32gather_pd(zero, g.FS, k, m, 8));
    }
    for (int s = 0;; ++s) {
      const __m128i sv = _mm_set1_epi32(s);
      const __m128i m32 = _mm_cmpgt_epi32(cj, sv);
      if (_mm_movemask_epi8(m32) == 0) break;
      const __m256d m = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(m32));
      const __m128i k = _mm_mask_i32gather_epi32(_mm_setzero_si128(), reinterpret_cast<const int*>(g.JP),
                                                 _mm_add_epi32(js0, sv), m32, 4);
      sx = _mm256_sub_pd(sx, _mm256_mask_i32gather_pd(zero, g.FX, k, m, 8));
      sy = _mm256_sub_pd(sy, _mm256_mask_i32gather_pd(zero, g.FY, k, m, 8));
      ts = _mm256_add_pd(ts, _mm256_mask_i32gather_pd(zero, g.FS, k, m, 8));
    }
    _mm256_storeu_pd(g.PFX + a, sx);
    _mm256_storeu_pd(g.PFY + a, sy);
    _mm256_storeu_pd(g.PT + a, _mm256_mul_pd(_mm256_loadu_pd(g.R + a), ts));
  }
  for (; a < a1; ++a) sum_one(g, a);
}

#else

[[gnu::optimize("no-tree-vectorize")]] void sum_lanes(const SumData& gref, std::size_t a0, std::size_t a1) {
  const SumData g = gref;  // a local copy: the stores below cannot alias it
  for (std::size_t a = a0; a < a1; ++a) sum_one(g, a);
}

#endif
