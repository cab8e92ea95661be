#include "contact/pair_kernel.hpp"

#include "core/reduce.hpp"
#include "integrate/kick.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

// GCC 12 warns that the undefined pass-through operand of the AVX-512 shuffle intrinsics
// "may be used uninitialized" (it is not used: no mask).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace crumble {

namespace {

// Pairs per block of the fused pass: 512 pairs of per-pair data (about 40 KB read and
// written) stay in L1/L2 until the powders that end in the block are summed.
constexpr std::size_t pair_block_size = 512;

struct PairData {
  const PackedParticle* P;
  const double* X;
  const double* Y;
  const double* VX;
  const double* VY;
  const double* W;
  const double* R;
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

PairData pair_data(const Particles& p, const Box& box, ContactList& cl, double dt) {
  PairData q;
  q.P = cl.packed.data();
  q.X = p.x.data();
  q.Y = p.y.data();
  q.VX = p.vx.data();
  q.VY = p.vy.data();
  q.W = p.omega.data();
  q.R = p.radius.data();
  q.I = cl.i.data();
  q.J = cl.j.data();
  q.IMX = cl.imx.data();
  q.IMY = cl.imy.data();
  q.KH = cl.kh.data();
  q.PULL = cl.pull.data();
  q.DS = cl.ds.data();
  q.DMAX = cl.dmax.data();
  q.FX = cl.fx.data();
  q.FY = cl.fy.data();
  q.FS = cl.fs.data();
  q.TOUCH = cl.touching.data();
  q.lx = box.lx();
  q.ly = box.ly();
  q.dt = dt;
  return q;
}

#ifdef CRUMBLE_AVX512

// Loads the packed lines of powders idx[0..8) and transposes them into one vector per
// field: 8 loads and 22 shuffles instead of 6 gathers of 8 doubles, which cost about
// four times as much here.
[[gnu::always_inline]] inline void load_packed(const PackedParticle* __restrict P, const std::uint32_t* idx,
                                               V8d& x, V8d& y, V8d& vx, V8d& vy, V8d& wr, V8d& r) {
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
}

[[gnu::always_inline]] inline V8d load8(__mmask8 m, const double* p) { return _mm512_maskz_loadu_pd(m, p); }
[[gnu::always_inline]] inline V8d load8_image(__mmask8 m, const std::int8_t* p) {
  return _mm512_cvtepi32_pd(_mm256_cvtepi8_epi32(_mm_maskz_loadu_epi8(m, p)));
}
[[gnu::always_inline]] inline void store8(__mmask8 m, double* p, V8d v) { _mm512_mask_storeu_pd(p, m, v.v); }

// Loads and stores of 8 pairs from k on: plain when Full, masked to the lanes in m
// otherwise. Only the memory access differs, never the arithmetic.
template <bool Full>
struct Lanes8 {
  std::size_t k;
  __mmask8 m;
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

// The first two stages of 8 pairs: positions to distance (one square root), then
// distance to normal, overlap and relative velocities (a division, a square root).
struct Distance8 {
  M8 touch;
  V8d dx, dy, r, sa, dvx, dvy, wr;
};

struct Geometry8 {
  M8 touch;
  V8d nx, ny, d, sd, ddot, vt;
};

template <bool Full>
[[gnu::always_inline]] inline Distance8 distance8(const PairData& q, const Lanes8<Full>& l, const std::uint32_t* ip,
                                                  const std::uint32_t* jp) {
  V8d xa, ya, vxa, vya, wra, ra, xb, yb, vxb, vyb, wrb, rb;
  load_packed(q.P, ip, xa, ya, vxa, vya, wra, ra);
  load_packed(q.P, jp, xb, yb, vxb, vyb, wrb, rb);
  Distance8 s;
  s.dx = xb + l.load_image(q.IMX) * q.lx - xa;
  s.dy = yb + l.load_image(q.IMY) * q.ly - ya;
  const V8d r2 = s.dx * s.dx + s.dy * s.dy;
  s.sa = ra + rb;
  s.touch = Full ? (r2 < s.sa * s.sa) : (r2 < s.sa * s.sa) & M8{l.m};
  s.r = lane_sqrt(r2);
  s.dvx = vxb - vxa;
  s.dvy = vyb - vya;
  s.wr = wra + wrb;
  return s;
}

[[gnu::always_inline]] inline Geometry8 geometry8(const Distance8& s) {
  const V8d inv_r = V8d(1.0) / s.r;
  Geometry8 g;
  g.touch = s.touch;
  g.nx = s.dx * inv_r;
  g.ny = s.dy * inv_r;
  g.d = select(s.touch, s.sa - s.r, V8d(0.0));
  g.sd = lane_sqrt(g.d);
  g.ddot = -(s.dvx * g.nx + s.dvy * g.ny);
  g.vt = (s.dvy * g.nx - s.dvx * g.ny) - s.wr;
  return g;
}

// Second stage: the law, history and outputs. Returns the touching lanes.
template <class Adh, BranchRule B, FrictionCap C, bool Full>
[[gnu::always_inline]] inline unsigned law8(const PairData& q, const LawConstants& c, const Lanes8<Full>& l,
                                            const Geometry8& g) {
  constexpr bool uses_pull = Adh::enabled || C == FrictionCap::Shifted;
  const V8d zero(0.0);
  V8d ds = l.load(q.DS);
  V8d dmax = zero;
  if constexpr (B == BranchRule::Unloading) dmax = l.load(q.DMAX);
  const V8d pull = uses_pull ? l.load(q.PULL) : zero;
  V8d fn, fs;
  ContactLaw<Adh>::template eval_v<B, C>(c, l.load(q.KH), pull, g.d, g.sd, g.ddot, g.vt, q.dt, ds, dmax, fn, fs);
  fn = select(g.touch, fn, zero);
  fs = select(g.touch, fs, zero);
  l.store(q.DS, select(g.touch, ds, zero));
  if constexpr (B == BranchRule::Unloading) l.store(q.DMAX, select(g.touch, dmax, zero));
  l.store(q.FX, -fn * g.nx - fs * g.ny);
  l.store(q.FY, -fn * g.ny + fs * g.nx);
  l.store(q.FS, fs);
  l.store_mask(q.TOUCH, g.touch);
  return g.touch.m;
}

// The pair loop over [k0, k1), 8 pairs per step, software-pipelined in three stages:
// each step issues the distances of pairs k+16.., the geometry of k+8.. and the law of
// k.., so that their long sqrt/div chains overlap. The last, partial group runs the same
// arithmetic with masked loads and stores, so every pair gets the same result wherever
// the block boundaries fall.
template <class Adh, BranchRule B, FrictionCap C>
std::size_t pair_block(const PairData& qref, const LawConstants c, std::size_t k0, std::size_t k1) {
  const PairData q = qref;  // a local copy: the stores below cannot alias it
  std::size_t count = 0;
  std::size_t k = k0;
  auto law = [&](const Lanes8<true>& l, const Geometry8& g) {
    count += static_cast<std::size_t>(__builtin_popcount(law8<Adh, B, C>(q, c, l, g)));
  };
  if (k + 16 <= k1) {
    Geometry8 g = geometry8(distance8(q, Lanes8<true>{k, 0xff}, q.I + k, q.J + k));
    Distance8 s = distance8(q, Lanes8<true>{k + 8, 0xff}, q.I + k + 8, q.J + k + 8);
    for (; k + 24 <= k1; k += 8) {
      const Distance8 sn = distance8(q, Lanes8<true>{k + 16, 0xff}, q.I + k + 16, q.J + k + 16);
      const Geometry8 gn = geometry8(s);
      law(Lanes8<true>{k, 0xff}, g);
      g = gn;
      s = sn;
    }
    law(Lanes8<true>{k, 0xff}, g);
    law(Lanes8<true>{k + 8, 0xff}, geometry8(s));
    k += 16;
  }
  for (; k + 8 <= k1; k += 8) law(Lanes8<true>{k, 0xff}, geometry8(distance8(q, Lanes8<true>{k, 0xff}, q.I + k, q.J + k)));
  if (k < k1) {
    const std::size_t nv = k1 - k;
    std::uint32_t ti[8], tj[8];
    for (std::size_t i = 0; i < 8; ++i) {  // pad with the first pair: every line loaded is a real powder
      ti[i] = q.I[k + (i < nv ? i : 0)];
      tj[i] = q.J[k + (i < nv ? i : 0)];
    }
    const Lanes8<false> l{k, static_cast<__mmask8>((1u << nv) - 1u)};
    count += static_cast<std::size_t>(__builtin_popcount(law8<Adh, B, C>(q, c, l, geometry8(distance8(q, l, ti, tj)))));
  }
  return count;
}

#else  // no AVX-512: the same law one pair at a time

// Not auto-vectorized: a vector body with a scalar remainder could round a pair
// differently depending on where the block (hence the thread) boundaries fall.
template <class Adh, BranchRule B, FrictionCap C>
[[gnu::optimize("no-tree-vectorize")]] std::size_t pair_block(const PairData& q, const LawConstants c,
                                                              std::size_t k0, std::size_t k1) {
  const double* __restrict X = q.X;
  const double* __restrict Y = q.Y;
  const double* __restrict VX = q.VX;
  const double* __restrict VY = q.VY;
  const double* __restrict W = q.W;
  const double* __restrict R = q.R;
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
    const std::uint32_t a = I[k], b = J[k];
    const double dx = X[b] + IMX[k] * lx - X[a];
    const double dy = Y[b] + IMY[k] * ly - Y[a];
    const double r2 = dx * dx + dy * dy;
    const double sa = R[a] + R[b];
    const bool touch = r2 < sa * sa;
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    const double dvx = VX[b] - VX[a], dvy = VY[b] - VY[a];
    const double wra = W[a] * R[a], wrb = W[b] * R[b];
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

using BlockFn = std::size_t (*)(const PairData&, LawConstants, std::size_t, std::size_t);

template <class Adh>
BlockFn pick_block(const ContactParams& cp) {
  return dispatch_law(cp, []<BranchRule B, FrictionCap C>() -> BlockFn { return &pair_block<Adh, B, C>; });
}

BlockFn pick_block(const ContactParams& cp) {
  return cp.chi > 0.0 ? pick_block<PaperAdhesion>(cp) : pick_block<NoAdhesion>(cp);
}

struct GatherData {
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

GatherData gather_data(Particles& p, const ContactList& cl) {
  GatherData g;
  g.IS = cl.istart.data();
  g.JS = cl.jstart.data();
  g.JP = cl.jpairs.data();
  g.FX = cl.fx.data();
  g.FY = cl.fy.data();
  g.FS = cl.fs.data();
  g.R = p.radius.data();
  g.PFX = p.fx.data();
  g.PFY = p.fy.data();
  g.PT = p.torque.data();
  return g;
}

// The per-powder sum of its pair forces: pairs where it is i, in pair order, then where
// it is j, in pair order. Additions only (and one product), so every code path that
// runs it gives the same bits.
[[gnu::always_inline]] inline void gather_one(const GatherData& g, std::uint32_t a) {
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

// Sums the powders [b, e) whose pairs as j all have i >= lo (computed by this thread),
// appends the others to deferred, and kicks the summed ones when kick is given.
void gather_range(const GatherData& g, const std::uint32_t* I, std::size_t b, std::size_t e, std::size_t lo,
                  std::vector<std::uint32_t>& deferred, const KickDrift* kick) {
  std::size_t run = b;  // start of the present run of summed powders
  for (std::size_t a = b; a < e; ++a) {
    const std::uint32_t j0 = g.JS[a];
    if (j0 != g.JS[a + 1] && I[g.JP[j0]] < lo) {  // JP is in pair order: its first pair has the smallest i
      deferred.push_back(static_cast<std::uint32_t>(a));
      if (kick != nullptr && run < a) kick_range<false>(*kick, run, a);
      run = a + 1;
      continue;
    }
    gather_one(g, static_cast<std::uint32_t>(a));
  }
  if (kick != nullptr && run < e) kick_range<false>(*kick, run, e);
}

// Sums the powders idx[0..m) and kicks them (runs of consecutive indices through
// kick_range, as Engine::kick does for all powders).
void gather_list(const GatherData& g, const std::uint32_t* idx, std::size_t m, const KickDrift* kick) {
  for (std::size_t q = 0; q < m; ++q) gather_one(g, idx[q]);
  if (kick == nullptr) return;
  std::size_t s = 0;
  while (s < m) {
    std::size_t e = s + 1;
    while (e < m && idx[e] == idx[e - 1] + 1) ++e;
    kick_range<false>(*kick, idx[s], idx[e - 1] + std::size_t{1});
    s = e;
  }
}

// Makes sure the per-pair output arrays exist (a list loaded from an old checkpoint or
// built by hand may lack them).
void size_outputs(ContactList& cl) {
  const std::size_t np = cl.size();
  if (cl.fx.size() != np) cl.fx.assign(np, 0.0);
  if (cl.fy.size() != np) cl.fy.assign(np, 0.0);
  if (cl.fs.size() != np) cl.fs.assign(np, 0.0);
  if (cl.touching.size() != np) cl.touching.assign(np, 0);
  if (cl.dmax.size() != np) cl.dmax.assign(np, 0.0);
}

}  // namespace

void pack_particles(const Particles& p, ContactList& cl) {
  const std::size_t n = p.size();
  cl.packed.resize(n);
  PackedParticle* __restrict P = cl.packed.data();
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t i = 0; i < n; ++i)
    P[i] = {p.x[i], p.y[i], p.vx[i], p.vy[i], p.omega[i] * p.radius[i], p.radius[i], 0.0, 0.0};
}

std::size_t pair_forces(const Particles& p, const Box& box, ContactList& cl, const ContactParams& cp, double dt,
                        bool advance) {
  size_outputs(cl);
  pack_particles(p, cl);
  const std::size_t np = cl.size();
  const PairData q = pair_data(p, box, cl, advance ? dt : 0.0);
  const LawConstants c(cp);
  const BlockFn block = pick_block(cp);
  const std::size_t nb = (np + pair_block_size - 1) / pair_block_size;
  std::size_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count) if (np > parallel_min)
  for (std::size_t b = 0; b < nb; ++b)
    count += block(q, c, b * pair_block_size, std::min(np, (b + 1) * pair_block_size));
  return count;
}

void gather_forces(Particles& p, const ContactList& cl) {
  const std::size_t n = p.size();
  const GatherData g = gather_data(p, cl);
  constexpr std::size_t chunk = 256;
  const std::size_t nb = (n + chunk - 1) / chunk;
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t b = 0; b < nb; ++b) {
    std::uint32_t idx[chunk];
    const std::size_t a0 = b * chunk, a1 = std::min(n, a0 + chunk);
    for (std::size_t a = a0; a < a1; ++a) idx[a - a0] = static_cast<std::uint32_t>(a);
    gather_list(g, idx, a1 - a0, nullptr);
  }
}

std::size_t pair_forces_gather(Particles& p, const Box& box, ContactList& cl, const ContactParams& cp, double dt,
                               bool advance, const HalfKick* kick, bool packed_fresh) {
  size_outputs(cl);
  if (!packed_fresh || cl.packed.size() != p.size()) pack_particles(p, cl);
  const std::size_t n = p.size();
  const PairData q = pair_data(p, box, cl, advance ? dt : 0.0);
  const GatherData g = gather_data(p, cl);
  const LawConstants c(cp);
  const BlockFn block = pick_block(cp);
  const std::uint32_t* __restrict IS = cl.istart.data();
  const std::uint32_t* __restrict I = cl.i.data();
  const int nt = n > parallel_min ? omp_get_max_threads() : 1;
  if (cl.deferred_scratch.size() < static_cast<std::size_t>(nt)) cl.deferred_scratch.resize(nt);
  KickDrift kq{};
  if (kick != nullptr) {
    kq.h = kick->h;
    kq.vx_r = kick->vx_rigid;
    kq.vy_r = kick->vy_rigid;
    kq.G = p.group.data();
    kq.FX = p.fx.data();
    kq.FY = p.fy.data();
    kq.T = p.torque.data();
    kq.IM = p.inv_mass.data();
    kq.II = p.inv_inertia.data();
    kq.VX = p.vx.data();
    kq.VY = p.vy.data();
    kq.W = p.omega.data();
  }
  std::size_t count = 0;
#pragma omp parallel num_threads(nt) reduction(+ : count)
  {
    // Each thread owns the powders [a0, a1) and the pairs they are i of. A powder is
    // summed (and kicked) by its thread right after the block holding its last pair as
    // i, unless one of its pairs as j belongs to another thread (i < a0): those wait for
    // the barrier.
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t T = static_cast<std::size_t>(omp_get_num_threads());
    // Equal shares of pairs (the pair loop is the larger part of the work).
    auto split = [&](std::size_t u) -> std::size_t {
      if (u == 0) return 0;
      if (u == T) return n;
      const std::size_t want = static_cast<std::size_t>(IS[n]) * u / T;
      return static_cast<std::size_t>(std::lower_bound(IS, IS + n, want) - IS);
    };
    const std::size_t a0 = split(t), a1 = split(t + 1);
    auto& deferred = cl.deferred_scratch[t];
    deferred.clear();
    const KickDrift* kp = kick != nullptr ? &kq : nullptr;
    std::size_t a = a0, k = IS[a0];
    const std::size_t kend = IS[a1];
    for (;;) {
      std::size_t e = a;  // powders whose pairs as i all lie below k
      while (e < a1 && IS[e + 1] <= k) ++e;
      gather_range(g, I, a, e, a0, deferred, kp);
      a = e;
      if (k >= kend) break;
      const std::size_t k1 = std::min(kend, k + pair_block_size);
      count += block(q, c, k, k1);
      k = k1;
    }
#pragma omp barrier
    // The waiting powders of all threads, shared out evenly (their sums and kicks do not
    // depend on which thread does them).
    std::size_t total = 0;
    for (std::size_t u = 0; u < T; ++u) total += cl.deferred_scratch[u].size();
    const std::size_t d0 = total * t / T, d1 = total * (t + 1) / T;
    std::size_t base = 0;
    for (std::size_t u = 0; u < T && base < d1; ++u) {
      const auto& list = cl.deferred_scratch[u];
      const std::size_t lo = std::max(d0, base), hi = std::min(d1, base + list.size());
      if (lo < hi) gather_list(g, list.data() + (lo - base), hi - lo, kp);
      base += list.size();
    }
  }
  return count;
}

}  // namespace crumble
