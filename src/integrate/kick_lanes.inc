// kick_range (integrate/kick.hpp) for one lane set: included by contact/pair_block.inc
// inside its lane set's namespace, so that each copy is compiled for its instruction set
// and no inline function is shared between them. Loads and stores go through that
// file's Lanes, as the pair loop's do.
// Engine::kick's arithmetic for the powders [i0, i1); with Drift also the drift, the
// packed copy and whether any powder moved more than sqrt(lim) from (X0, Y0). 8 powders
// at a time with AVX-512, 4 with AVX2 (masked at the end: the same arithmetic for every
// powder wherever the range starts), one at a time otherwise.

#ifdef CRUMBLE_AVX512
// GCC 12 warns that the undefined pass-through operand of the AVX-512 shuffle intrinsics
// "may be used uninitialized" (it is not used: no mask).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// 8 powders from l.k on (the pair loop's Lanes: all 8 when Full, which only changes the
// loads and stores, not the arithmetic). Returns whether one moved too far (Drift).
template <bool Drift, bool Full>
[[gnu::always_inline]] inline bool kick8(const KickDrift& q, const Lanes<Full>& l) {
  const std::size_t i = l.k;
  const __mmask8 m = l.m;
  auto ld = [&](const double* a) { return l.load(a); };
  auto st = [&](double* a, V8d v) { l.store(a, v); };
  const V8d zero(0.0);
  const __m128i g = Full ? _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q.G + i)) : _mm_maskz_loadu_epi8(m, q.G + i);
  const M8 free{static_cast<__mmask8>(_mm_cmpeq_epi8_mask(g, _mm_set1_epi8(static_cast<char>(Group::Free))))};
  const M8 rig{static_cast<__mmask8>(_mm_cmpeq_epi8_mask(g, _mm_set1_epi8(static_cast<char>(Group::Rigid))))};
  const V8d im = ld(q.IM);
  const V8d vx = ld(q.VX) + q.h * ld(q.FX) * im;
  const V8d vy = ld(q.VY) + q.h * ld(q.FY) * im;
  const V8d w = ld(q.W) + q.h * ld(q.T) * ld(q.II);
  const V8d vx1 = select(free, vx, select(rig, V8d(q.vx_r), V8d(q.vx_f)));
  const V8d vy1 = select(free, vy, select(rig, V8d(q.vy_r), zero));
  const V8d w1 = select(free, w, zero);
  st(q.VX, vx1);
  st(q.VY, vy1);
  st(q.W, w1);
  if constexpr (!Drift) {
    return false;
  } else {
    const V8d x = ld(q.X) + q.dt * vx1;
    const V8d y = ld(q.Y) + q.dt * vy1;
    st(q.X, x);
    st(q.Y, y);
    const V8d ex = x - ld(q.X0), ey = y - ld(q.Y0);
    const M8 far = ex * ex + ey * ey > q.lim;
    // The packed lines (PackedParticle): the pair loop's transpose, columns to rows.
    const V8d r = ld(q.R);
    const V8d wr = w1 * r;
    const __m512d t0 = _mm512_unpacklo_pd(x.v, y.v), t1 = _mm512_unpackhi_pd(x.v, y.v);
    const __m512d t2 = _mm512_unpacklo_pd(vx1.v, vy1.v), t3 = _mm512_unpackhi_pd(vx1.v, vy1.v);
    const __m512d t4 = _mm512_unpacklo_pd(wr.v, r.v), t5 = _mm512_unpackhi_pd(wr.v, r.v);
    const __m512d t6 = _mm512_setzero_pd();
    const __m512d u0 = _mm512_shuffle_f64x2(t0, t2, 0x88), u1 = _mm512_shuffle_f64x2(t0, t2, 0xdd);
    const __m512d u2 = _mm512_shuffle_f64x2(t1, t3, 0x88), u3 = _mm512_shuffle_f64x2(t1, t3, 0xdd);
    const __m512d u4 = _mm512_shuffle_f64x2(t4, t6, 0x88), u5 = _mm512_shuffle_f64x2(t4, t6, 0xdd);
    const __m512d u6 = _mm512_shuffle_f64x2(t5, t6, 0x88), u7 = _mm512_shuffle_f64x2(t5, t6, 0xdd);
    const __m512d row[8] = {_mm512_shuffle_f64x2(u0, u4, 0x88), _mm512_shuffle_f64x2(u2, u6, 0x88),
                            _mm512_shuffle_f64x2(u1, u5, 0x88), _mm512_shuffle_f64x2(u3, u7, 0x88),
                            _mm512_shuffle_f64x2(u0, u4, 0xdd), _mm512_shuffle_f64x2(u2, u6, 0xdd),
                            _mm512_shuffle_f64x2(u1, u5, 0xdd), _mm512_shuffle_f64x2(u3, u7, 0xdd)};
    for (unsigned u = 0; u < 8; ++u)
      if (Full || ((m >> u) & 1u)) _mm512_store_pd(&q.P[i + u].x, row[u]);
    return any(Full ? far : far & l.valid());
  }
}

template <bool Drift>
int kick_lanes(const KickDrift& q, std::size_t i0, std::size_t i1) {
  bool over = false;
  std::size_t i = i0;
  for (; i + 8 <= i1; i += 8) over |= kick8<Drift, true>(q, Lanes<true>::at(i));
  if (i < i1) over |= kick8<Drift, false>(q, Lanes<false>::at(i, i1 - i));
  return over ? 1 : 0;
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#elif defined(CRUMBLE_AVX2)

// 4 powders from l.k on (the first l.nv; all 4 when Full): kick8's arithmetic on V4d.
template <bool Drift, bool Full>
[[gnu::always_inline]] inline bool kick4(const KickDrift& q, const Lanes<Full>& l) {
  const std::size_t i = l.k, nv = l.nv;
  auto ld = [&](const double* a) { return l.load(a); };
  auto st = [&](double* a, V4d v) { l.store(a, v); };
  const V4d zero(0.0);
  std::uint8_t gb[4] = {0, 0, 0, 0};
  for (std::size_t u = 0; u < nv; ++u) gb[u] = q.G[i + u];
  std::int32_t g4;
  __builtin_memcpy(&g4, gb, 4);
  const __m256i g = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(g4));
  const M4 free{_mm256_castsi256_pd(_mm256_cmpeq_epi64(g, _mm256_set1_epi64x(static_cast<long long>(Group::Free))))};
  const M4 rig{_mm256_castsi256_pd(_mm256_cmpeq_epi64(g, _mm256_set1_epi64x(static_cast<long long>(Group::Rigid))))};
  const V4d im = ld(q.IM);
  const V4d vx = ld(q.VX) + q.h * ld(q.FX) * im;
  const V4d vy = ld(q.VY) + q.h * ld(q.FY) * im;
  const V4d w = ld(q.W) + q.h * ld(q.T) * ld(q.II);
  const V4d vx1 = select(free, vx, select(rig, V4d(q.vx_r), V4d(q.vx_f)));
  const V4d vy1 = select(free, vy, select(rig, V4d(q.vy_r), zero));
  const V4d w1 = select(free, w, zero);
  st(q.VX, vx1);
  st(q.VY, vy1);
  st(q.W, w1);
  if constexpr (!Drift) {
    return false;
  } else {
    const V4d x = ld(q.X) + q.dt * vx1;
    const V4d y = ld(q.Y) + q.dt * vy1;
    st(q.X, x);
    st(q.Y, y);
    const V4d ex = x - ld(q.X0), ey = y - ld(q.Y0);
    const M4 far = (ex * ex + ey * ey > q.lim) & l.valid();
    // The packed lines: (x, y, vx, vy) by a 4x4 transpose, (wr, r, 0, 0) by a 4x2 one.
    const V4d r = ld(q.R);
    const V4d wr = w1 * r;
    const __m256d t0 = _mm256_unpacklo_pd(x.v, y.v), t1 = _mm256_unpackhi_pd(x.v, y.v);
    const __m256d t2 = _mm256_unpacklo_pd(vx1.v, vy1.v), t3 = _mm256_unpackhi_pd(vx1.v, vy1.v);
    const __m256d u0 = _mm256_unpacklo_pd(wr.v, r.v), u1 = _mm256_unpackhi_pd(wr.v, r.v);
    const __m256d z = _mm256_setzero_pd();
    const __m256d lo[4] = {_mm256_permute2f128_pd(t0, t2, 0x20), _mm256_permute2f128_pd(t1, t3, 0x20),
                           _mm256_permute2f128_pd(t0, t2, 0x31), _mm256_permute2f128_pd(t1, t3, 0x31)};
    const __m256d hi[4] = {_mm256_permute2f128_pd(u0, z, 0x20), _mm256_permute2f128_pd(u1, z, 0x20),
                           _mm256_permute2f128_pd(u0, z, 0x31), _mm256_permute2f128_pd(u1, z, 0x31)};
    for (std::size_t u = 0; u < nv; ++u) {
      _mm256_store_pd(&q.P[i + u].x, lo[u]);
      _mm256_store_pd(&q.P[i + u].x + 4, hi[u]);
    }
    return any(far);
  }
}

template <bool Drift>
int kick_lanes(const KickDrift& q, std::size_t i0, std::size_t i1) {
  bool over = false;
  std::size_t i = i0;
  for (; i + 4 <= i1; i += 4) over |= kick4<Drift, true>(q, Lanes<true>::at(i));
  if (i < i1) over |= kick4<Drift, false>(q, Lanes<false>::at(i, i1 - i));
  return over ? 1 : 0;
}

#else
template <bool Drift>
[[gnu::optimize("no-tree-vectorize")]] int kick_lanes(const KickDrift& q, std::size_t i0, std::size_t i1) {
  int over = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    const std::uint8_t g = q.G[i];
    const bool free = g == static_cast<std::uint8_t>(Group::Free);
    const bool rig = g == static_cast<std::uint8_t>(Group::Rigid);
    const double vx = q.VX[i] + q.h * q.FX[i] * q.IM[i];
    const double vy = q.VY[i] + q.h * q.FY[i] * q.IM[i];
    const double w = q.W[i] + q.h * q.T[i] * q.II[i];
    const double vx1 = free ? vx : (rig ? q.vx_r : q.vx_f);
    const double vy1 = free ? vy : (rig ? q.vy_r : 0.0);
    q.VX[i] = vx1;
    q.VY[i] = vy1;
    q.W[i] = free ? w : 0.0;
    if constexpr (Drift) {
      const double x = q.X[i] + q.dt * vx1;
      const double y = q.Y[i] + q.dt * vy1;
      q.X[i] = x;
      q.Y[i] = y;
      const double ex = x - q.X0[i], ey = y - q.Y0[i];
      over |= (ex * ex + ey * ey > q.lim) ? 1 : 0;
      q.P[i] = {x, y, vx1, vy1, (free ? w : 0.0) * q.R[i], q.R[i], 0.0, 0.0};
    }
  }
  return over;
}
#endif

