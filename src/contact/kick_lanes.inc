// kick_range (contact/kick.hpp) for one lane set: included by contact/pair_block.inc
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

// The packed lines (PackedParticle) i + u for the bits u of `which`, from one vector per
// field: the pair loop's transpose, columns to rows.
[[gnu::always_inline]] inline void store_lines8(PackedParticle* P, std::size_t i, unsigned which, V8d x, V8d y, V8d vx,
                                                V8d vy, V8d wr, V8d r, V8d w) {
  const __m512d zero = _mm512_setzero_pd();
  const __m512d t0 = _mm512_unpacklo_pd(x.v, y.v), t1 = _mm512_unpackhi_pd(x.v, y.v);
  const __m512d t2 = _mm512_unpacklo_pd(vx.v, vy.v), t3 = _mm512_unpackhi_pd(vx.v, vy.v);
  const __m512d t4 = _mm512_unpacklo_pd(wr.v, r.v), t5 = _mm512_unpackhi_pd(wr.v, r.v);
  const __m512d t6 = _mm512_unpacklo_pd(w.v, zero), t7 = _mm512_unpackhi_pd(w.v, zero);
  const __m512d u0 = _mm512_shuffle_f64x2(t0, t2, 0x88), u1 = _mm512_shuffle_f64x2(t0, t2, 0xdd);
  const __m512d u2 = _mm512_shuffle_f64x2(t1, t3, 0x88), u3 = _mm512_shuffle_f64x2(t1, t3, 0xdd);
  const __m512d u4 = _mm512_shuffle_f64x2(t4, t6, 0x88), u5 = _mm512_shuffle_f64x2(t4, t6, 0xdd);
  const __m512d u6 = _mm512_shuffle_f64x2(t5, t7, 0x88), u7 = _mm512_shuffle_f64x2(t5, t7, 0xdd);
  const __m512d row[8] = {_mm512_shuffle_f64x2(u0, u4, 0x88), _mm512_shuffle_f64x2(u2, u6, 0x88),
                          _mm512_shuffle_f64x2(u1, u5, 0x88), _mm512_shuffle_f64x2(u3, u7, 0x88),
                          _mm512_shuffle_f64x2(u0, u4, 0xdd), _mm512_shuffle_f64x2(u2, u6, 0xdd),
                          _mm512_shuffle_f64x2(u1, u5, 0xdd), _mm512_shuffle_f64x2(u3, u7, 0xdd)};
  for (unsigned u = 0; u < 8; ++u)
    if ((which >> u) & 1u) _mm512_store_pd(&P[i + u].x, row[u]);
}

// The lanes of l whose byte in a (groups, skip marks) is v; the lanes past l's end: none.
template <bool Full>
[[gnu::always_inline]] inline M8 lanes_equal(const Lanes<Full>& l, const std::uint8_t* a, std::uint8_t v) {
  const __m128i b = Full ? _mm_loadl_epi64(reinterpret_cast<const __m128i*>(a + l.k)) : _mm_maskz_loadu_epi8(l.m, a + l.k);
  return M8{static_cast<__mmask8>(_mm_cmpeq_epi8_mask(b, _mm_set1_epi8(static_cast<char>(v))) & l.m)};
}

// The lines i.. i + nv - 1 as one vector per field (the lanes past nv repeat line i).
[[gnu::always_inline]] inline void load_lines8(const PackedParticle* P, std::size_t i, std::size_t nv, V8d& x,
                                               V8d& y, V8d& vx, V8d& vy, V8d& r, V8d& w) {
  std::uint32_t idx[8];
  for (std::uint32_t u = 0; u < 8; ++u) idx[u] = static_cast<std::uint32_t>(i + (u < nv ? u : 0));
  V8d wr;
  load_packed(P, idx, x, y, vx, vy, wr, r, &w);
}

// 8 powders from l.k on (the pair loop's Lanes: all 8 when Full, which only changes the
// loads and stores, not the arithmetic). Returns whether one moved too far (Drift).
template <bool Drift, bool Full>
[[gnu::always_inline]] inline bool kick8(const KickDrift& q, const Lanes<Full>& l) {
  const std::size_t i = l.k;
  const __mmask8 m = l.m;
  auto ld = [&](const double* a) { return l.load(a); };
  auto st = [&](double* a, V8d v) { l.store(a, v); };
  const V8d zero(0.0);
  const M8 free = lanes_equal(l, q.G, static_cast<std::uint8_t>(Group::Free));
  const M8 rig = lanes_equal(l, q.G, static_cast<std::uint8_t>(Group::Rigid));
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
    const V8d r = ld(q.R);
    store_lines8(q.P, i, Full ? 0xffu : m, x, y, vx1, vy1, w1 * r, r, w1);
    return any(Full ? far : far & l.valid());
  }
}

// The force pass's kick of 8 powders from l.k on (PassKick): kick8's arithmetic on the
// half-step state of the packed lines; with Ahead also kick8<true>'s on the result.
template <bool Ahead, bool Full>
[[gnu::always_inline]] inline bool pass8(const PassKick& q, const Lanes<Full>& l) {
  const std::size_t i = l.k;
  const __mmask8 m = l.m;
  auto ld = [&](const double* a) { return l.load(a); };
  auto st = [&](double* a, V8d v) { l.store(a, v); };
  const V8d zero(0.0);
  V8d x, y, vx, vy, r, w;
  load_lines8(q.P, i, Full ? 8 : static_cast<std::size_t>(__builtin_popcount(m)), x, y, vx, vy, r, w);
  const M8 free = lanes_equal(l, q.G, static_cast<std::uint8_t>(Group::Free));
  const M8 rig = lanes_equal(l, q.G, static_cast<std::uint8_t>(Group::Rigid));
  const V8d im = ld(q.IM), fx = ld(q.FX), fy = ld(q.FY), t = ld(q.T), ii = ld(q.II);
  const V8d vx1 = select(free, vx + q.h * fx * im, select(rig, V8d(q.vx_r), V8d(q.vx_f)));
  const V8d vy1 = select(free, vy + q.h * fy * im, select(rig, V8d(q.vy_r), zero));
  const V8d w1 = select(free, w + q.h * t * ii, zero);
  st(q.X, x);
  st(q.Y, y);
  st(q.VX, vx1);
  st(q.VY, vy1);
  st(q.W, w1);
  if constexpr (!Ahead) {
    return false;
  } else {
    const M8 look = free & lanes_equal(l, q.S, 0);  // free and not left out
    const V8d vx2 = vx1 + q.h * fx * im, vy2 = vy1 + q.h * fy * im, w2 = w1 + q.h * t * ii;
    const V8d x2 = x + q.dt * vx2, y2 = y + q.dt * vy2;
    const V8d ex = x2 - ld(q.X0), ey = y2 - ld(q.Y0);
    const M8 far = ex * ex + ey * ey > q.lim;
    store_lines8(q.P, i, look.m, x2, y2, vx2, vy2, w2 * r, r, w2);
    return any(far & look);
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

template <bool Ahead>
int pass_lanes(const PassKick& q, std::size_t i0, std::size_t i1) {
  bool over = false;
  std::size_t i = i0;
  for (; i + 8 <= i1; i += 8) over |= pass8<Ahead, true>(q, Lanes<true>::at(i));
  if (i < i1) over |= pass8<Ahead, false>(q, Lanes<false>::at(i, i1 - i));
  return over ? 1 : 0;
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#elif defined(CRUMBLE_AVX2)

// The packed lines i + u for the bits u of `which`: (x, y, vx, vy) and (wr, r, w, 0) by
// 4x4 transposes.
[[gnu::always_inline]] inline void store_lines4(PackedParticle* P, std::size_t i, unsigned which, V4d x, V4d y, V4d vx,
                                                V4d vy, V4d wr, V4d r, V4d w) {
  const __m256d z = _mm256_setzero_pd();
  const __m256d t0 = _mm256_unpacklo_pd(x.v, y.v), t1 = _mm256_unpackhi_pd(x.v, y.v);
  const __m256d t2 = _mm256_unpacklo_pd(vx.v, vy.v), t3 = _mm256_unpackhi_pd(vx.v, vy.v);
  const __m256d u0 = _mm256_unpacklo_pd(wr.v, r.v), u1 = _mm256_unpackhi_pd(wr.v, r.v);
  const __m256d v0 = _mm256_unpacklo_pd(w.v, z), v1 = _mm256_unpackhi_pd(w.v, z);
  const __m256d lo[4] = {_mm256_permute2f128_pd(t0, t2, 0x20), _mm256_permute2f128_pd(t1, t3, 0x20),
                         _mm256_permute2f128_pd(t0, t2, 0x31), _mm256_permute2f128_pd(t1, t3, 0x31)};
  const __m256d hi[4] = {_mm256_permute2f128_pd(u0, v0, 0x20), _mm256_permute2f128_pd(u1, v1, 0x20),
                         _mm256_permute2f128_pd(u0, v0, 0x31), _mm256_permute2f128_pd(u1, v1, 0x31)};
  for (unsigned u = 0; u < 4; ++u)
    if ((which >> u) & 1u) {
      _mm256_store_pd(&P[i + u].x, lo[u]);
      _mm256_store_pd(&P[i + u].x + 4, hi[u]);
    }
}

// The lanes of l whose byte in a (groups, skip marks) is v; the lanes past l's end: none.
template <bool Full>
[[gnu::always_inline]] inline M4 lanes_equal(const Lanes<Full>& l, const std::uint8_t* a, std::uint8_t v) {
  std::uint8_t b[4] = {0, 0, 0, 0};
  for (std::size_t u = 0; u < l.nv; ++u) b[u] = a[l.k + u];
  std::int32_t b4;
  __builtin_memcpy(&b4, b, 4);
  const __m256i g = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(b4));
  return M4{_mm256_castsi256_pd(_mm256_cmpeq_epi64(g, _mm256_set1_epi64x(v)))} & l.valid();
}

// The lines i.. i + nv - 1 as one vector per field (the lanes past nv repeat line i).
[[gnu::always_inline]] inline void load_lines4(const PackedParticle* P, std::size_t i, std::size_t nv, V4d& x,
                                               V4d& y, V4d& vx, V4d& vy, V4d& r, V4d& w) {
  std::uint32_t idx[4];
  for (std::uint32_t u = 0; u < 4; ++u) idx[u] = static_cast<std::uint32_t>(i + (u < nv ? u : 0));
  V4d wr;
  load_packed(P, idx, x, y, vx, vy, wr, r, &w);
}

// 4 powders from l.k on (the first l.nv; all 4 when Full): kick8's arithmetic on V4d.
template <bool Drift, bool Full>
[[gnu::always_inline]] inline bool kick4(const KickDrift& q, const Lanes<Full>& l) {
  const std::size_t i = l.k, nv = l.nv;
  auto ld = [&](const double* a) { return l.load(a); };
  auto st = [&](double* a, V4d v) { l.store(a, v); };
  const V4d zero(0.0);
  const M4 free = lanes_equal(l, q.G, static_cast<std::uint8_t>(Group::Free));
  const M4 rig = lanes_equal(l, q.G, static_cast<std::uint8_t>(Group::Rigid));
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
    const V4d r = ld(q.R);
    store_lines4(q.P, i, Full ? 0xfu : (1u << nv) - 1u, x, y, vx1, vy1, w1 * r, r, w1);
    return any(far);
  }
}

// The force pass's kick of 4 powders from l.k on: pass8's arithmetic on V4d.
template <bool Ahead, bool Full>
[[gnu::always_inline]] inline bool pass4(const PassKick& q, const Lanes<Full>& l) {
  const std::size_t i = l.k, nv = l.nv;
  auto ld = [&](const double* a) { return l.load(a); };
  auto st = [&](double* a, V4d v) { l.store(a, v); };
  const V4d zero(0.0);
  V4d x, y, vx, vy, r, w;
  load_lines4(q.P, i, nv, x, y, vx, vy, r, w);
  const M4 free = lanes_equal(l, q.G, static_cast<std::uint8_t>(Group::Free));
  const M4 rig = lanes_equal(l, q.G, static_cast<std::uint8_t>(Group::Rigid));
  const V4d im = ld(q.IM), fx = ld(q.FX), fy = ld(q.FY), t = ld(q.T), ii = ld(q.II);
  const V4d vx1 = select(free, vx + q.h * fx * im, select(rig, V4d(q.vx_r), V4d(q.vx_f)));
  const V4d vy1 = select(free, vy + q.h * fy * im, select(rig, V4d(q.vy_r), zero));
  const V4d w1 = select(free, w + q.h * t * ii, zero);
  st(q.X, x);
  st(q.Y, y);
  st(q.VX, vx1);
  st(q.VY, vy1);
  st(q.W, w1);
  if constexpr (!Ahead) {
    return false;
  } else {
    const M4 look = free & lanes_equal(l, q.S, 0);  // free and not left out
    const V4d vx2 = vx1 + q.h * fx * im, vy2 = vy1 + q.h * fy * im, w2 = w1 + q.h * t * ii;
    const V4d x2 = x + q.dt * vx2, y2 = y + q.dt * vy2;
    const V4d ex = x2 - ld(q.X0), ey = y2 - ld(q.Y0);
    const M4 far = (ex * ex + ey * ey > q.lim) & look;
    store_lines4(q.P, i, look.bits(), x2, y2, vx2, vy2, w2 * r, r, w2);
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

template <bool Ahead>
int pass_lanes(const PassKick& q, std::size_t i0, std::size_t i1) {
  bool over = false;
  std::size_t i = i0;
  for (; i + 4 <= i1; i += 4) over |= pass4<Ahead, true>(q, Lanes<true>::at(i));
  if (i < i1) over |= pass4<Ahead, false>(q, Lanes<false>::at(i, i1 - i));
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
      q.P[i] = {x, y, vx1, vy1, (free ? w : 0.0) * q.R[i], q.R[i], free ? w : 0.0, 0.0};
    }
  }
  return over;
}

template <bool Ahead>
[[gnu::optimize("no-tree-vectorize")]] int pass_lanes(const PassKick& q, std::size_t i0, std::size_t i1) {
  int over = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    const PackedParticle l = q.P[i];
    const std::uint8_t g = q.G[i];
    const bool free = g == static_cast<std::uint8_t>(Group::Free);
    const bool rig = g == static_cast<std::uint8_t>(Group::Rigid);
    const double vx1 = free ? l.vx + q.h * q.FX[i] * q.IM[i] : (rig ? q.vx_r : q.vx_f);
    const double vy1 = free ? l.vy + q.h * q.FY[i] * q.IM[i] : (rig ? q.vy_r : 0.0);
    const double w1 = free ? l.w + q.h * q.T[i] * q.II[i] : 0.0;
    q.X[i] = l.x;
    q.Y[i] = l.y;
    q.VX[i] = vx1;
    q.VY[i] = vy1;
    q.W[i] = w1;
    if constexpr (Ahead) {
      if (!free || q.S[i] != 0) continue;
      const double vx2 = vx1 + q.h * q.FX[i] * q.IM[i];
      const double vy2 = vy1 + q.h * q.FY[i] * q.IM[i];
      const double w2 = w1 + q.h * q.T[i] * q.II[i];
      const double x = l.x + q.dt * vx2, y = l.y + q.dt * vy2;
      const double ex = x - q.X0[i], ey = y - q.Y0[i];
      over |= (ex * ex + ey * ey > q.lim) ? 1 : 0;
      q.P[i] = {x, y, vx2, vy2, w2 * l.r, l.r, w2, 0.0};
    }
  }
  return over;
}
#endif

