// Neighbour search against brute force, periodic wrap included; history carried.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "neighbor/contact_list.hpp"
#include "support/engine_builders.hpp"

using namespace crumble;
using namespace crumble::test;

namespace {
std::set<std::pair<std::int64_t, std::int64_t>> brute(const Particles& p, const Box& box, double skin) {
  std::set<std::pair<std::int64_t, std::int64_t>> s;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
      dx += box.image_shift_x(dx);
      dy += box.image_shift_y(dy);
      const double rc = p.radius[a] + p.radius[b] + skin;
      if (dx * dx + dy * dy < rc * rc) s.insert(std::minmax(p.id[a], p.id[b]));
    }
  return s;
}
}  // namespace

TEST(ContactList, EqualsBruteForceOnRandomPolydisperse) {
  for (bool py : {true, false})
    for (unsigned seed : {1u, 2u, 3u}) {
      Engine e;
      random_packing(e, 23, 17, 1e-4, 0.3, 0.0, seed, py, 1.9);
      // Push some powders across the periodic edges.
      e.p.x[0] = e.box.xlo + 1e-6;
      e.p.x[1] = e.box.xhi - 1e-6;
      const double skin = 2e-5;
      CellList cells;
      cells.build(e.p, e.box, 2.6e-4 + skin);
      ContactList cl;
      cl.build(e.p, e.box, cells, skin, paper_contact(1.0, 0, 0));
      std::set<std::pair<std::int64_t, std::int64_t>> got;
      for (std::size_t k = 0; k < cl.size(); ++k) {
        const auto key = std::minmax(e.p.id[cl.i[k]], e.p.id[cl.j[k]]);
        EXPECT_TRUE(got.insert(key).second) << "duplicate pair";
      }
      const auto want = brute(e.p, e.box, skin);
      EXPECT_EQ(got, want) << "seed " << seed << " periodic_y " << py;
      EXPECT_GT(want.size(), 200u);
      // The CSR indices cover every pair once from each side.
      std::size_t nj = 0;
      for (std::size_t a = 0; a < e.p.size(); ++a) nj += cl.jstart[a + 1] - cl.jstart[a];
      EXPECT_EQ(nj, cl.size());
      EXPECT_EQ(cl.istart.back(), cl.size());
    }
}

TEST(ContactList, HistorySurvivesRebuildSortAndWrap) {
  Engine e;
  random_packing(e, 12, 12, 1e-4, 0.2, 0.0, 7, true, 1.95);
  e.cp = paper_contact(1.0, 0, 0);
  e.set.skin = 2e-5;
  e.set.dt = 1e-8;
  e.init();
  auto& cl = e.contacts_mut();
  ASSERT_GT(cl.size(), 10u);
  // Tag every listed pair with a history value derived from its ids.
  auto tag = [](std::int64_t a, std::int64_t b) { return 1e-9 * static_cast<double>(std::min(a, b) * 1000 + std::max(a, b)); };
  for (std::size_t k = 0; k < cl.size(); ++k) cl.ds[k] = tag(e.p.id[cl.i[k]], e.p.id[cl.j[k]]);
  // Shift every powder by a box width and a half (wrap; the sort then reorders them).
  const auto ids_before = e.p.id;
  for (auto& x : e.p.x) x += 1.5 * e.box.lx();
  e.rebuild();
  EXPECT_NE(ids_before, e.p.id);
  const auto& cl2 = e.contacts();
  EXPECT_GT(cl2.size(), 10u);
  for (std::size_t k = 0; k < cl2.size(); ++k)
    EXPECT_EQ(cl2.ds[k], tag(e.p.id[cl2.i[k]], e.p.id[cl2.j[k]]));
}

// Two powders far apart swap places: their old pairs leave the list and new ones come in.
// Every pair of the rebuilt list carries its history if it was listed before and starts
// at zero if not, with the spatial sort (the particles reordered) and without it.
TEST(ContactList, RebuildKeepsTheHistoryOfListedPairsOnlyWithAndWithoutSort) {
  for (int sort_every : {1, 0}) {
    Engine e;
    random_packing(e, 12, 12, 1e-4, 0.2, 0.0, 5, true, 1.95);
    e.cp = paper_contact(1.0, 0, 0);
    e.set.skin = 2e-5;
    e.set.dt = 1e-8;
    e.set.sort_every = sort_every;
    e.init();
    auto& cl = e.contacts_mut();
    std::map<std::pair<std::int64_t, std::int64_t>, double> before;
    for (std::size_t k = 0; k < cl.size(); ++k) {
      const auto key = std::minmax(e.p.id[cl.i[k]], e.p.id[cl.j[k]]);
      cl.ds[k] = 1e-9 * static_cast<double>(key.first * 1000 + key.second + 1);
      cl.dmax[k] = 2.0 * cl.ds[k];
      before[key] = cl.ds[k];
    }
    const std::size_t a = 0, b = e.p.size() / 2 + 5;
    std::swap(e.p.x[a], e.p.x[b]);
    std::swap(e.p.y[a], e.p.y[b]);
    const auto ids_before = e.p.id;
    e.rebuild();
    EXPECT_EQ(sort_every == 1, ids_before != e.p.id);
    const auto& cl2 = e.contacts();
    std::size_t kept = 0, fresh = 0;
    for (std::size_t k = 0; k < cl2.size(); ++k) {
      const auto it = before.find(std::minmax(e.p.id[cl2.i[k]], e.p.id[cl2.j[k]]));
      const double want = it == before.end() ? 0.0 : it->second;
      EXPECT_EQ(cl2.ds[k], want);
      EXPECT_EQ(cl2.dmax[k], 2.0 * want);
      ++(it == before.end() ? fresh : kept);
    }
    EXPECT_GT(fresh, 2u) << "sort_every " << sort_every;
    EXPECT_GT(kept, cl2.size() / 2) << "sort_every " << sort_every;
  }
}
