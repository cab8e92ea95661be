// The run's crack analysis: the D_f box window's parameters (analysis.box_min_size,
// analysis.box_min_occupancy) reach the box count.
#include <algorithm>

#include <gtest/gtest.h>

#include "analysis/run_analysis.hpp"

using namespace crumble;

namespace {

// 64 x 32 touching powders on a square grid (periodic in x); the contacts between rows
// 15 and 16 break: rows 15 and 16 are the crack powders, a straight band two rows thick.
struct Band {
  Particles p;
  Box box;
  std::vector<std::pair<std::int64_t, std::int64_t>> initial, final_contacts;
  static constexpr double a = 1e-4;
  Band() {
    const int nx = 64, ny = 32;
    box = Box{0.0, nx * 2 * a, -1e-3, ny * 2 * a + 1e-3, false};
    auto id = [&](int i, int j) { return static_cast<std::int64_t>(j * nx + i); };
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) p.add((2 * i + 1) * a, (2 * j + 1) * a, a, 0, 0, 0, Group::Free, 2480, id(i, j));
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::int64_t u = id(i, j), v = id((i + 1) % nx, j);
        initial.emplace_back(std::min(u, v), std::max(u, v));
        final_contacts.emplace_back(std::min(u, v), std::max(u, v));
        if (j + 1 < ny) {
          initial.emplace_back(id(i, j), id(i, j + 1));
          if (j != 15) final_contacts.emplace_back(id(i, j), id(i, j + 1));
        }
      }
  }
};

}  // namespace

TEST(RunAnalysis, BoxWindowParametersReachTheBoxCount) {
  const Band b;
  const auto r0 = analyze_fracture(b.p, b.box, b.initial, b.final_contacts, RunAnalysisOptions{});
  ASSERT_TRUE(r0.has_fractal);
  EXPECT_EQ(r0.cracks.n_kept, 128u);
  // The default: boxes from one diameter; the fit starts at the first size whose occupied
  // boxes hold at least 8 crack powders on average (128 / N_c >= 8).
  const auto& x = r0.boxes;
  EXPECT_NEAR(x.sizes.front(), 2 * Band::a, 1e-12);
  ASSERT_GT(x.fit_first, 0u);
  EXPECT_GE(128.0 / static_cast<double>(x.centre_counts[x.fit_first]), 8.0);
  EXPECT_LT(128.0 / static_cast<double>(x.centre_counts[x.fit_first - 1]), 8.0);

  // A crack map's reading: boxes from an eighth of a diameter, every size fitted.
  RunAnalysisOptions all;
  all.box_min_size = 0.125;
  all.box_min_occupancy = 0;
  const auto r1 = analyze_fracture(b.p, b.box, b.initial, b.final_contacts, all);
  EXPECT_NEAR(r1.boxes.sizes.front(), 0.25 * Band::a, 1e-12);  // 512 columns of 0.025 mm
  EXPECT_EQ(r1.boxes.fit_first, 0u);
  // The band's thickness shows at the small boxes and pulls the slope above a line's.
  EXPECT_GT(r1.boxes.fractal_dimension, 1.3);
  EXPECT_LT(r1.boxes.fractal_dimension, 1.9);
  EXPECT_EQ(r1.cracks.n_kept, r0.cracks.n_kept);  // the crack powders do not depend on the window
}

TEST(RunAnalysis, EveryPowderCrackedIsFilledInBothWindows) {
  Band b;
  b.final_contacts.clear();  // every contact broken: the crack powders fill the sample
  const auto r0 = analyze_fracture(b.p, b.box, b.initial, b.final_contacts, RunAnalysisOptions{});
  RunAnalysisOptions all;
  all.box_min_size = 0.125;
  all.box_min_occupancy = 0;
  const auto r1 = analyze_fracture(b.p, b.box, b.initial, b.final_contacts, all);
  EXPECT_EQ(r0.cracks.n_kept, 64u * 32u);
  EXPECT_NEAR(r0.boxes.fractal_dimension, 2.0, 0.05);
  EXPECT_NEAR(r1.boxes.fractal_dimension, 2.0, 0.05);
}
