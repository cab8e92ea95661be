#include "neighbor/contact_list.hpp"

#include "core/reduce.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <omp.h>

namespace crumble {

namespace {
std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

}  // namespace

bool skip_pair(std::uint8_t gi, std::uint8_t gj) {
  return gi == gj && gi != static_cast<std::uint8_t>(Group::Free);
}

void ContactList::save_history(const Particles& p) {
  const std::size_t np = size();
  saved_.resize(np);
  saved_index_.resize(np);
#pragma omp parallel for schedule(static) if (np > parallel_min)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint64_t key = pair_key(p.id[i[k]], p.id[j[k]]);
    saved_[k] = {key, ds[k], dmax[k]};
    saved_index_[k] = {key, static_cast<std::uint32_t>(k)};
  }
  std::sort(saved_index_.begin(), saved_index_.end(), [](const KeyAt& a, const KeyAt& b) { return a.key < b.key; });
  saved_valid_ = true;
}

void ContactList::build(const Particles& p, const Box& box, const CellList& cells, double skin,
                        const ContactParams& cp) {
  const std::size_t n = p.size();
  if (n >= (std::size_t{1} << 32)) throw std::runtime_error("too many particles for 32-bit pair indices");
  if (!saved_valid_) save_history(p);
  saved_valid_ = false;
  const auto& old = saved_;
  const auto& index = saved_index_;
  // The saved entry of key, or nullptr: first the few entries after the last one found
  // (hint, per thread), else a binary search. Keys are unique, so the result does not
  // depend on the way it was found.
  auto find_saved = [&](std::uint64_t key, std::size_t& hint) -> const Saved* {
    constexpr std::size_t window = 4;
    for (std::size_t w = hint; w < hint + window && w < old.size(); ++w)
      if (old[w].key == key) {
        hint = w + 1;
        return &old[w];
      }
    auto it = std::lower_bound(index.begin(), index.end(), key, [](const KeyAt& o, std::uint64_t v) { return o.key < v; });
    if (it == index.end() || it->key != key) return nullptr;
    hint = std::size_t{it->at} + 1;
    return &old[it->at];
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
#pragma omp parallel if (n > parallel_min)
  {
    std::size_t hint = 0;
#pragma omp for schedule(static)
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
        if (const Saved* h = find_saved(pair_key(p.id[a], p.id[b]), hint)) {
          ds[k] = h->ds;
          dmax[k] = h->dmax;
        } else {
          ds[k] = 0.0;
          dmax[k] = 0.0;
        }
        ++k;
      });
    }
  }

  // Transposed index: pairs by j, in increasing pair order (counting sort).
  jstart.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) ++jstart[j[k] + 1];
  for (std::size_t a = 0; a < n; ++a) jstart[a + 1] += jstart[a];
  jpairs.resize(np);
  std::vector<std::uint32_t> fill(jstart.begin(), jstart.end() - 1);
  for (std::size_t k = 0; k < np; ++k) jpairs[fill[j[k]]++] = static_cast<std::uint32_t>(k);
}

}  // namespace crumble
