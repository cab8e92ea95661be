#include "neighbor/contact_list.hpp"

#include "core/reduce.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <omp.h>

namespace crumble {

bool skip_pair(std::uint8_t gi, std::uint8_t gj) {
  return gi == gj && gi != static_cast<std::uint8_t>(Group::Free);
}

void ContactList::keep_history() {
  saved_istart_.swap(istart);
  saved_j_.swap(j);
  saved_ds_.swap(ds);
  saved_dmax_.swap(dmax);
  saved_valid_ = true;
}

void ContactList::save_history(const std::vector<std::uint32_t>& order) {
  keep_history();
  saved_slot_ = order;
}

void ContactList::build(const Particles& p, const Box& box, const CellList& cells, double skin,
                        const ContactParams& cp) {
  const std::size_t n = p.size();
  if (n >= (std::size_t{1} << 32)) throw std::runtime_error("too many particles for 32-bit pair indices");
  if (!saved_valid_) {
    keep_history();
    saved_slot_.clear();
  }
  saved_valid_ = false;
  // A list saved for another particle count (none yet, or a hand-made one) carries nothing.
  const bool have_saved = saved_istart_.size() == n + 1 && (saved_slot_.empty() || saved_slot_.size() == n);
  const std::uint32_t* slot = saved_slot_.empty() ? nullptr : saved_slot_.data();
  // The saved pair of the particles now at a and b, or -1.
  auto find_saved = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
    if (!have_saved) return -1;
    const std::uint32_t oa = slot ? slot[a] : a, ob = slot ? slot[b] : b;
    const std::uint32_t lo = std::min(oa, ob), hi = std::max(oa, ob);
    for (std::uint32_t k = saved_istart_[lo]; k < saved_istart_[lo + 1]; ++k)
      if (saved_j_[k] == hi) return k;
    return -1;
  };

  const double lx = box.lx(), ly = box.ly();
  const double kh_material = Hertz::material(cp.hertz);
  // Visits the candidate partners of particle a (index order > a), in a fixed order.
  auto visit = [&](std::uint32_t a, auto&& emit) {
    int st[9];
    const int m = cells.stencil(static_cast<int>(cells.cell_of[a]), box.periodic_y, st);
    const double xa = p.x[a], ya = p.y[a], ra = p.radius[a] + skin;
    for (int s = 0; s < m; ++s) {
      for (std::uint32_t q = cells.start[st[s]]; q < cells.start[st[s] + 1]; ++q) {
        const std::uint32_t b = cells.items[q];
        if (b <= a || skip_pair(p.group[a], p.group[b])) continue;
        double dx = p.x[b] - xa, dy = p.y[b] - ya;
        const double ix = -std::nearbyint(dx / lx);
        const double iy = box.periodic_y ? -std::nearbyint(dy / ly) : 0.0;
        dx += ix * lx;
        dy += iy * ly;
        const double rc = ra + p.radius[b];
        if (dx * dx + dy * dy < rc * rc) emit(b, static_cast<std::int8_t>(ix), static_cast<std::int8_t>(iy));
      }
    }
  };

  // Pass 1: count per particle; pass 2: fill. Same order for any thread count.
  istart.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t a = 0; a < n; ++a) {
    std::uint32_t c = 0;
    visit(static_cast<std::uint32_t>(a), [&](std::uint32_t, std::int8_t, std::int8_t) { ++c; });
    istart[a + 1] = c;
  }
  for (std::size_t a = 0; a < n; ++a) istart[a + 1] += istart[a];
  const std::size_t np = istart[n];
  i.resize(np);
  j.resize(np);
  imx.resize(np);
  imy.resize(np);
  kh.resize(np);
  pull.resize(np);
  ds.resize(np);
  dmax.resize(np);
  fx.assign(np, 0.0);
  fy.assign(np, 0.0);
  fs.assign(np, 0.0);
  touching.assign(np, 0);
#pragma omp parallel for schedule(static) if (n > parallel_min)
    for (std::size_t a = 0; a < n; ++a) {
      std::uint32_t k = istart[a];
      visit(static_cast<std::uint32_t>(a), [&](std::uint32_t b, std::int8_t ix, std::int8_t iy) {
        i[k] = static_cast<std::uint32_t>(a);
        j[k] = b;
        imx[k] = ix;
        imy[k] = iy;
        const double ai = p.radius[a], aj = p.radius[b];
        kh[k] = Hertz::k_H(kh_material, ai, aj);
        pull[k] = cp.chi > 0.0 ? PaperAdhesion::pull(kh[k], PaperAdhesion::d0(cp.chi, ai, aj)) : 0.0;
        const std::int64_t h = find_saved(static_cast<std::uint32_t>(a), b);
        ds[k] = h >= 0 ? saved_ds_[h] : 0.0;
        dmax[k] = h >= 0 ? saved_dmax_[h] : 0.0;
        ++k;
      });
    }

  // Transposed index: pairs by j, in increasing pair order. A counting sort in which
  // each thread counts, then fills, its own consecutive share of the pairs: the same
  // lists on any thread count.
  jstart.assign(n + 1, 0);
  jpairs.resize(np);
  const int T = np > parallel_min ? omp_get_max_threads() : 1;
  jfill_.assign(static_cast<std::size_t>(T) * n, 0);
#pragma omp parallel num_threads(T)
  {
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t k0 = np * t / nt, k1 = np * (t + 1) / nt;
    std::uint32_t* c = jfill_.data() + t * n;
    for (std::size_t k = k0; k < k1; ++k) ++c[j[k]];
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
      std::uint32_t s = 0;
      for (std::size_t u = 0; u < nt; ++u) s += jfill_[u * n + a];
      jstart[a + 1] = s;
    }
#pragma omp single
    for (std::size_t a = 0; a < n; ++a) jstart[a + 1] += jstart[a];
#pragma omp for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
      std::uint32_t off = jstart[a];
      for (std::size_t u = 0; u < nt; ++u) {
        const std::uint32_t m = jfill_[u * n + a];
        jfill_[u * n + a] = off;
        off += m;
      }
    }
    for (std::size_t k = k0; k < k1; ++k) jpairs[c[j[k]]++] = static_cast<std::uint32_t>(k);
  }
}

}  // namespace crumble
