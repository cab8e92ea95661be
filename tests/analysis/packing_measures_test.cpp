#include "analysis/packing_measures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace crumble {
namespace {

// A dense hexagonal crystal of touching discs (pitch p, 20 per row, rows 0-7) under a
// looser one (pitch 10/9 p, 18 per row, rows 8-15); row 0 the black layer, row 15 the
// gray; ids in reverse slot order. The crack flags (by id) mark the dense rows 2-4.
struct TwoCrystals {
  Particles p;
  Box box;
  std::vector<std::uint8_t> crack_by_id;
  TwoCrystals() {
    const double a = 1e-4, p1 = 2 * a, p2 = p1 * 20.0 / 18.0;
    box.xlo = 0, box.xhi = 20 * p1;
    struct Row {
      double pitch, y;
      int n;
    };
    std::vector<Row> rows;
    double y = 0;
    for (int j = 0; j < 16; ++j) {
      const double pitch = j < 8 ? p1 : p2;
      if (j > 0) y += std::sqrt(3.0) / 2 * pitch;
      rows.push_back({pitch, y, j < 8 ? 20 : 18});
    }
    const int n = 20 * 8 + 18 * 8;
    crack_by_id.assign(n, 0);
    int k = 0;
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < rows[j].n; ++i, ++k) {
        const Group g = j == 0 ? Group::Fixed : j == 15 ? Group::Rigid : Group::Free;
        const std::int64_t id = n - 1 - k;
        p.add(rows[j].pitch * (i + 0.5 * (j % 2)), rows[j].y, a, 0, 0, 0, g, 1000.0, id);
        if (j >= 2 && j <= 4) crack_by_id[id] = 1;
      }
  }
};

TEST(AnalysisPackingMeasures, TheRegistryNamesEveryScalarInOrder) {
  const TwoCrystals c;
  const PackingReport r = measure_packing(c.p, c.box, c.crack_by_id, PackingOptions{});
  const auto keys = packing_keys();
  ASSERT_EQ(keys.size(), r.scalars.size());
  for (std::size_t k = 0; k < keys.size(); ++k) EXPECT_EQ(r.scalars[k].first, keys[k]);
  for (const char* f : {"psi6", "psi6_angle", "local_free_area", "cell_area", "tessellation_edge"}) {
    ASSERT_NE(r.field(f), nullptr) << f;
    EXPECT_EQ(r.field(f)->size(), c.p.size()) << f;
  }
  EXPECT_EQ(r.field("nothing"), nullptr);
  EXPECT_TRUE(std::isnan(r.value("nothing")));
}

TEST(AnalysisPackingMeasures, TwoCrystalsCrackedInTheDenseOne) {
  const TwoCrystals c;
  const PackingReport r = measure_packing(c.p, c.box, c.crack_by_id, PackingOptions{});
  EXPECT_DOUBLE_EQ(r.value("order_powders"), 20 * 7 + 18 * 7);  // the free powders; the layers' cells hold the edges
  const double dense = 1 - std::numbers::pi / (2 * std::sqrt(3.0));
  const double loose = 1 - std::numbers::pi / (2 * std::sqrt(3.0)) * (18.0 / 20.0) * (18.0 / 20.0);
  // The crack powders, found by id, are all in the dense crystal's interior.
  EXPECT_NEAR(r.value("crack_local_free_area_mean"), dense, 1e-9);
  EXPECT_LT(r.value("local_free_area_crack_rank_corr"), -0.3);
  EXPECT_GT(r.value("local_free_area_mean"), dense + 0.3 * (loose - dense));
  EXPECT_LT(r.value("local_free_area_mean"), loose);
  // The loose crystal's cells (s = 0.265) are holes at the default 0.2, none at 0.3.
  EXPECT_GT(r.value("large_hole_fraction"), 18.0 * 5 / 266);
  EXPECT_LT(r.value("large_hole_fraction"), 18.0 * 7.5 / 266);
  PackingOptions o;
  o.large_hole = 0.3;
  EXPECT_DOUBLE_EQ(measure_packing(c.p, c.box, c.crack_by_id, o).value("large_hole_fraction"), 0.0);
  // Both crystals have rows along x: psi_6 = 1 but at the interface.
  EXPECT_GT(r.value("psi6_global"), 0.9);
  EXPECT_GT(r.value("psi6_local"), r.value("psi6_global") - 1e-12);
  // g_6 stays near 1 over the range (6 diameters, half the height): the fitted decay
  // length is far beyond it (131 diameters), not infinite only for the interface.
  EXPECT_GT(r.value("g6_decay_length"), 50.0);
  // Without crack flags the crack keys are null.
  const PackingReport none = measure_packing(c.p, c.box, {}, PackingOptions{});
  EXPECT_TRUE(std::isnan(none.value("crack_local_free_area_mean")));
  EXPECT_NEAR(none.value("psi6_global"), r.value("psi6_global"), 1e-15);
}

}  // namespace
}  // namespace crumble
