#include "contact/pair_kernel.hpp"

#include "contact/pair_block.hpp"

#include "core/reduce.hpp"
#include "contact/kick.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace crumble {

namespace {

// Pairs per block of the fused pass: 512 pairs of per-pair data (about 40 KB read and
// written) stay in L1/L2 until the powders that end in the block are summed.
constexpr std::size_t pair_block_size = 512;

PairData pair_data(const Box& box, ContactList& cl, double dt) {
  PairData q;
  q.P = cl.packed.data();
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

BlockFn pick_block(const ContactParams& cp) {
  switch (lane_set()) {
    case LaneSet::AVX512: return pick_block_avx512(cp);
    case LaneSet::AVX2: return pick_block_avx2(cp);
    default: return pick_block_scalar(cp);
  }
}

// The per-powder sums (contact/sum_lanes.inc): pairs where it is i, in pair order, then
// where it is j, in pair order, on every lane set.
SumData gather_data(Particles& p, const ContactList& cl) {
  SumData g;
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

struct Summer {
  SumData g;
  SumFn fn;
  void run(std::size_t a0, std::size_t a1) const { fn(g, a0, a1); }
};

// The force pass's kick of a range of summed powders (contact/kick.hpp).
struct PassKicker {
  PassKick q;
  PassFn fn;
  int run(std::size_t i0, std::size_t i1) const { return fn(q, i0, i1); }
};

// Sums the powders [a0, a1) and kicks them when kick is given; the kick's displacement flag.
int sum_and_kick(const Summer& sum, const PassKicker* kick, std::size_t a0, std::size_t a1) {
  sum.run(a0, a1);
  return kick != nullptr ? kick->run(a0, a1) : 0;
}

// Sums the powders [b, e) whose pairs as j all come from this thread's pairs (pair
// index >= k0, i.e. i >= the thread's first powder, as the pairs are sorted by i),
// appends the others to deferred, and kicks the summed ones when kick is given. Returns
// the kick's displacement flag.
int gather_range(const Summer& sum, std::size_t b, std::size_t e, std::uint32_t k0,
                 std::vector<std::uint32_t>& deferred, const PassKicker* kick) {
  if (k0 == 0) return sum_and_kick(sum, kick, b, e);  // the first thread: nothing to wait for
  const SumData& g = sum.g;
  int over = 0;
  std::size_t run = b;  // start of the present run of powders to sum
  for (std::size_t a = b; a < e; ++a) {
    const std::uint32_t j0 = g.JS[a];
    if (j0 != g.JS[a + 1] && g.JP[j0] < k0) {  // JP is in pair order: its first pair has the smallest i
      deferred.push_back(static_cast<std::uint32_t>(a));
      if (run < a) over |= sum_and_kick(sum, kick, run, a);
      run = a + 1;
    }
  }
  if (run < e) over |= sum_and_kick(sum, kick, run, e);
  return over;
}

// Sums the powders idx[0..m) and kicks them (runs of consecutive indices at a time).
int gather_list(const Summer& sum, const std::uint32_t* idx, std::size_t m, const PassKicker* kick) {
  int over = 0;
  std::size_t s = 0;
  while (s < m) {
    std::size_t e = s + 1;
    while (e < m && idx[e] == idx[e - 1] + 1) ++e;
    over |= sum_and_kick(sum, kick, idx[s], idx[e - 1] + std::size_t{1});
    s = e;
  }
  return over;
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
    P[i] = {p.x[i], p.y[i], p.vx[i], p.vy[i], p.omega[i] * p.radius[i], p.radius[i], p.omega[i], 0.0};
}

std::size_t pair_forces(const Particles& p, const Box& box, ContactList& cl, const ContactParams& cp, double dt,
                        bool advance) {
  size_outputs(cl);
  pack_particles(p, cl);
  const std::size_t np = cl.size();
  const PairData q = pair_data(box, cl, advance ? dt : 0.0);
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
  const Summer sum{gather_data(p, cl), sum_fn()};
  constexpr std::size_t chunk = 256;
  const std::size_t nb = (n + chunk - 1) / chunk;
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t b = 0; b < nb; ++b) sum.run(b * chunk, std::min(n, (b + 1) * chunk));
}

std::size_t pair_forces_gather(Particles& p, const Box& box, ContactList& cl, const ContactParams& cp, double dt,
                               bool advance, const HalfKick* kick, bool packed_fresh, int* moved_far) {
  size_outputs(cl);
  if (!packed_fresh || cl.packed.size() != p.size()) pack_particles(p, cl);
  const std::size_t n = p.size();
  const PairData q = pair_data(box, cl, advance ? dt : 0.0);
  const Summer sum{gather_data(p, cl), sum_fn()};
  const LawConstants c(cp);
  const BlockFn block = pick_block(cp);
  const std::uint32_t* __restrict IS = cl.istart.data();
  const int nt = n > parallel_min ? omp_get_max_threads() : 1;
  if (cl.deferred_scratch.size() < static_cast<std::size_t>(nt)) cl.deferred_scratch.resize(nt);
  PassKicker kq{};
  if (kick != nullptr) {
    PassKick& k = kq.q;
    k.h = kick->h;
    k.dt = kick->dt;
    k.vx_r = kick->vx_rigid;
    k.vy_r = kick->vy_rigid;
    k.vx_f = kick->vx_fixed;
    k.lim = kick->lim;
    k.G = p.group.data();
    k.S = kick->skip;
    k.FX = p.fx.data();
    k.FY = p.fy.data();
    k.T = p.torque.data();
    k.IM = p.inv_mass.data();
    k.II = p.inv_inertia.data();
    k.X0 = kick->x0;
    k.Y0 = kick->y0;
    k.X = p.x.data();
    k.Y = p.y.data();
    k.VX = p.vx.data();
    k.VY = p.vy.data();
    k.W = p.omega.data();
    k.P = cl.packed.data();
    kq.fn = pass_fn(kick->ahead);
  }
  // Each thread owns the powders [a0, a1) and the pairs they are i of. A powder is summed
  // (and kicked) by its thread right after the block holding its last pair as i, unless
  // one of its pairs as j belongs to another thread (i < a0): those wait for the barrier.
  const PassKicker* kp = kick != nullptr ? &kq : nullptr;
  auto own_share = [&](std::size_t t, std::size_t T, std::size_t& count, int& over) {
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
    std::size_t a = a0, k = IS[a0];
    const std::size_t kend = IS[a1];
    for (;;) {
      std::size_t e = a;  // powders whose pairs as i all lie below k
      while (e < a1 && IS[e + 1] <= k) ++e;
      if (a < e) over |= gather_range(sum, a, e, IS[a0], deferred, kp);
      a = e;
      if (k >= kend) break;
      const std::size_t k1 = std::min(kend, k + pair_block_size);
      count += block(q, c, k, k1);
      k = k1;
    }
  };
  // After the barrier: the waiting powders of all threads, shared out evenly (their sums
  // and kicks do not depend on which thread does them).
  auto deferred_share = [&](std::size_t t, std::size_t T, int& over) {
    std::size_t total = 0;
    for (std::size_t u = 0; u < T; ++u) total += cl.deferred_scratch[u].size();
    const std::size_t d0 = total * t / T, d1 = total * (t + 1) / T;
    std::size_t base = 0;
    for (std::size_t u = 0; u < T && base < d1; ++u) {
      const auto& list = cl.deferred_scratch[u];
      const std::size_t lo = std::max(d0, base), hi = std::min(d1, base + list.size());
      if (lo < hi) over |= gather_list(sum, list.data() + (lo - base), hi - lo, kp);
      base += list.size();
    }
  };
  std::size_t count = 0;
  int over = 0;
  if (nt == 1) {
    // Outside OpenMP: a team of one still pays a futex system call at each barrier
    // (libgomp wakes its waiters unconditionally), a few microseconds per step.
    own_share(0, 1, count, over);
    deferred_share(0, 1, over);
  } else {
#pragma omp parallel num_threads(nt) reduction(+ : count) reduction(| : over)
    {
      const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t T = static_cast<std::size_t>(omp_get_num_threads());
      own_share(t, T, count, over);
#pragma omp barrier
      deferred_share(t, T, over);
    }
  }
  if (moved_far != nullptr) *moved_far = over;
  return count;
}

}  // namespace crumble
