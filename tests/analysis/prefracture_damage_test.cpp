// The damage before the fracture: an intact packing has none; a packing split by a cut
// loses exactly the contacts across it, and the powders on its two sides are the damaged
// ones; pairs inside a boundary layer do not count.
#include "analysis/prefracture_damage.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace crumble {
namespace {

using Pairs = std::vector<std::pair<std::int64_t, std::int64_t>>;

// n x n hexagonal crystal of touching unit-diameter discs (rows 0..n-1), ids shuffled
// against the slots so that ids and indices differ.
Particles crystal(int n) {
  Particles p;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = c + 0.5 * (r % 2), y = r * std::sqrt(3.0) / 2.0;
      const auto k = static_cast<std::int64_t>(r * n + c);
      p.add(x, y, 0.5, 0, 0, 0, Group::Free, 1.0, (k * 7) % (n * n));  // 7 is coprime to n * n below
    }
  return p;
}

// Id pairs closer than 1.01 diameters (no periodic images: the test crystal is open).
Pairs touching(const Particles& p) {
  Pairs out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j]) < 1.01) out.push_back(std::minmax(p.id[i], p.id[j]));
  return out;
}

TEST(PrefractureDamage, AnIntactPackingHasNone) {
  const Particles p = crystal(10);
  const Pairs c = touching(p);
  ASSERT_EQ(c.size(), 9u * 10u + 9u * 19u);  // 9 bonds per row, 19 between each two rows
  const auto d = prefracture_damage(p, c, c);
  EXPECT_EQ(d.formed_contacts, c.size());
  EXPECT_EQ(d.lost_contacts, 0u);
  EXPECT_EQ(d.free_powders, 100u);
  EXPECT_EQ(d.damaged_free, 0u);
  EXPECT_EQ(d.damaged_fraction(), 0.0);
}

TEST(PrefractureDamage, ACutLosesTheContactsAcrossItAndMarksTheRowsBesideIt) {
  const Particles before = crystal(10);
  Particles after = before;
  // A horizontal cut between rows 4 and 5: the upper half lifted by a fifth of a diameter.
  const double cut = 4.5 * std::sqrt(3.0) / 2.0;
  for (std::size_t i = 0; i < after.size(); ++i)
    if (after.y[i] > cut) after.y[i] += 0.2;
  const auto d = prefracture_damage(after, touching(before), touching(after));
  EXPECT_EQ(d.lost_contacts, 19u);  // the bonds between rows 4 and 5
  EXPECT_EQ(d.damaged_free, 20u);   // rows 4 and 5, and nothing else
  for (std::size_t i = 0; i < after.size(); ++i) {
    const int row = static_cast<int>(std::lround(before.y[i] / (std::sqrt(3.0) / 2.0)));
    EXPECT_EQ(d.damaged[i], row == 4 || row == 5 ? 1 : 0) << "powder " << i << " in row " << row;
  }
  EXPECT_DOUBLE_EQ(d.damaged_fraction(), 0.2);
  // Pair order and duplicates do not matter.
  Pairs swapped = touching(before);
  for (auto& pr : swapped) std::swap(pr.first, pr.second);
  swapped.push_back(swapped.front());
  const auto e = prefracture_damage(after, swapped, touching(after));
  EXPECT_EQ(e.lost_contacts, 19u);
  EXPECT_EQ(e.damaged_free, 20u);
}

TEST(PrefractureDamage, PairsInsideALayerDoNotCountAndLayersAreNotFree) {
  Particles p = crystal(10);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int row = static_cast<int>(std::lround(p.y[i] / (std::sqrt(3.0) / 2.0)));
    if (row == 0) p.group[i] = static_cast<std::uint8_t>(Group::Fixed);
    if (row == 9) p.group[i] = static_cast<std::uint8_t>(Group::Rigid);
  }
  const Pairs formed = touching(p);
  // Every pair inside the bottom row is gone, and one between rows 0 and 1.
  std::vector<std::int64_t> row_of_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    row_of_id[p.id[i]] = static_cast<int>(std::lround(p.y[i] / (std::sqrt(3.0) / 2.0)));
  Pairs now;
  bool dropped = false;
  for (const auto& pr : formed) {
    const auto ra = row_of_id[pr.first], rb = row_of_id[pr.second];
    if (ra == 0 && rb == 0) continue;
    if (!dropped && std::min(ra, rb) == 0 && std::max(ra, rb) == 1) {
      dropped = true;
      continue;
    }
    now.push_back(pr);
  }
  const auto d = prefracture_damage(p, formed, now);
  EXPECT_EQ(d.formed_contacts, formed.size() - 2u * 9u);  // rows 0 and 9 own 9 pairs each
  EXPECT_EQ(d.lost_contacts, 1u);
  EXPECT_EQ(d.free_powders, 80u);
  EXPECT_EQ(d.damaged_free, 1u);  // the row-1 powder; its black partner is not free
  EXPECT_DOUBLE_EQ(d.damaged_fraction(), 1.0 / 80.0);
  EXPECT_EQ(std::count(d.damaged.begin(), d.damaged.end(), 1), 2);
}

TEST(PrefractureDamage, UnknownIdsAreRefused) {
  const Particles p = crystal(4);
  EXPECT_THROW(prefracture_damage(p, {{0, 16}}, {}), std::invalid_argument);
  EXPECT_THROW(prefracture_damage(p, {{-1, 2}}, {}), std::invalid_argument);
}

TEST(PrefractureDamage, TheMapIsWritten) {
  const Particles p = crystal(6);
  const auto d = prefracture_damage(p, touching(p), {});
  Box box;
  box.xlo = -0.5;
  box.xhi = 6.0;
  const auto path = std::filesystem::temp_directory_path() / "crumble_prefracture_map.png";
  std::filesystem::remove(path);
  write_prefracture_map(path.string(), p, box, d, 200, "test");
  EXPECT_GT(std::filesystem::file_size(path), 100u);
}

}  // namespace
}  // namespace crumble
