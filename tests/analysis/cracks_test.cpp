#include "analysis/cracks.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace crumble {
namespace {

// A chain 0-1-...-(n-1) as index pairs.
std::vector<ContactPair> chain(std::int64_t from, std::int64_t to) {
  std::vector<ContactPair> c;
  for (std::int64_t i = from; i < to; ++i) c.push_back({i, i + 1});
  return c;
}

// Two strips of powders, 0..9 and 10..19, each a chain, plus rungs i -- i+10.
// Breaking rungs splits the strips: a crack along the strip boundary.
std::vector<ContactPair> ladder() {
  auto c = chain(0, 9);
  const auto upper = chain(10, 19);
  c.insert(c.end(), upper.begin(), upper.end());
  for (std::int64_t i = 0; i < 10; ++i) c.push_back({i, i + 10});
  return c;
}

TEST(AnalysisCracks, LongCrackKeptShortCrackDropped) {
  const auto initial = ladder();
  // Break rungs 0..3 (a crack of 8 powders: 0..3 and 10..13) and rung 8 (2 powders).
  std::vector<ContactPair> fin;
  for (const auto& p : initial) {
    const bool rung = p.b == p.a + 10;
    if (rung && (p.a <= 3 || p.a == 8)) continue;
    fin.push_back(p);
  }
  const auto r = find_cracks(20, initial, fin);
  EXPECT_EQ(r.n_crack, 10u);
  EXPECT_EQ(r.n_kept, 8u);
  EXPECT_EQ(r.n_dropped_clusters, 1u);
  EXPECT_EQ(r.n_dropped_powders, 2u);
  ASSERT_EQ(r.cluster_sizes.size(), 1u);
  EXPECT_EQ(r.cluster_sizes[0], 8u);
  for (int i : {0, 1, 2, 3, 10, 11, 12, 13}) {
    EXPECT_EQ(r.kept[i], 1) << i;
    EXPECT_EQ(r.cluster[i], 0) << i;
    EXPECT_EQ(r.lost[i], 1) << i;
  }
  for (int i : {8, 18}) {
    EXPECT_EQ(r.crack[i], 1) << i;
    EXPECT_EQ(r.kept[i], 0) << i;
    EXPECT_EQ(r.cluster[i], -1) << i;
  }
  for (int i : {4, 5, 6, 7, 9, 14, 15, 16, 17, 19}) {
    EXPECT_EQ(r.crack[i], 0) << i;
    EXPECT_EQ(r.lost[i], 0) << i;
  }
}

TEST(AnalysisCracks, ClustersFollowTheInitialNetworkAndMinClusterIsAParameter) {
  // Two separate 7-chains 0..6 and 7..13; every contact of both breaks. Powders 6 and 7
  // are not linked in the initial network, so they form two clusters.
  auto initial = chain(0, 6);
  const auto second = chain(7, 13);
  initial.insert(initial.end(), second.begin(), second.end());
  const auto r = find_cracks(14, initial, {});
  ASSERT_EQ(r.cluster_sizes.size(), 2u);
  EXPECT_EQ(r.cluster_sizes[0], 7u);
  EXPECT_EQ(r.cluster_sizes[1], 7u);
  EXPECT_EQ(r.cluster[0], 0);
  EXPECT_EQ(r.cluster[13], 1);
  CrackOptions o;
  o.min_cluster = 8;
  const auto r8 = find_cracks(14, initial, {}, o);
  EXPECT_EQ(r8.n_kept, 0u);
  EXPECT_EQ(r8.n_dropped_clusters, 2u);
  EXPECT_EQ(r8.n_crack, 14u);
}

TEST(AnalysisCracks, ThresholdTwoNeedsTwoLostContacts) {
  // A 3 x 3 grid of powders, 4-connected (12 contacts). Break all contacts of the
  // centre (4) and the edge 0-1.
  const int n = 9;
  std::vector<ContactPair> initial;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      if (i < 2) initial.push_back({3 * j + i, 3 * j + i + 1});
      if (j < 2) initial.push_back({3 * j + i, 3 * j + i + 3});
    }
  ASSERT_EQ(initial.size(), 12u);
  std::vector<ContactPair> fin;
  for (const auto& p : initial)
    if (p.a != 4 && p.b != 4 && !(p.a == 0 && p.b == 1)) fin.push_back(p);
  CrackOptions o;
  o.min_cluster = 1;
  const auto r1 = find_cracks(n, initial, fin, o);
  // Losing >= 1: 0 and 1 (edge 0-1), 1, 3, 5, 7 (their contact with 4), and 4.
  EXPECT_EQ(r1.n_crack, 6u);
  ASSERT_EQ(r1.cluster_sizes.size(), 1u);
  EXPECT_EQ(r1.cluster_sizes[0], 6u);
  EXPECT_EQ(r1.crack[2], 0);
  o.threshold = 2;
  const auto r2 = find_cracks(n, initial, fin, o);
  // Lost: 4 -> 4, 1 -> 2 (edge 0-1 and 1-4), 0 -> 1, 3/5/7 -> 1.
  EXPECT_EQ(r2.lost[4], 4);
  EXPECT_EQ(r2.lost[1], 2);
  EXPECT_EQ(r2.lost[0], 1);
  EXPECT_EQ(r2.n_crack, 2u);
  EXPECT_EQ(r2.crack[1], 1);
  EXPECT_EQ(r2.crack[4], 1);
  ASSERT_EQ(r2.cluster_sizes.size(), 1u);  // 1 and 4 touch initially
  EXPECT_EQ(r2.cluster_sizes[0], 2u);
}

TEST(AnalysisCracks, IdsMapToIndicesAndPairOrderDoesNotMatter) {
  // Powders listed in a shuffled order; contacts by id, the final list reversed pairs.
  const std::vector<std::int64_t> ids{40, 10, 30, 20};
  const std::vector<ContactPair> initial{{10, 20}, {20, 30}, {30, 40}, {20, 10}};
  const std::vector<ContactPair> fin{{20, 10}, {40, 30}, {50 - 10, 30}};
  CrackOptions o;
  o.min_cluster = 2;
  const auto r = find_cracks(ids, initial, fin, o);  // lost: 20-30 only
  EXPECT_EQ(r.lost, (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(r.kept, (std::vector<std::uint8_t>{0, 0, 1, 1}));
  EXPECT_THROW(find_cracks(ids, std::vector<ContactPair>{{10, 99}}, {}, o), std::invalid_argument);
  EXPECT_THROW(find_cracks(std::vector<std::int64_t>{1, 1}, {}, {}, o), std::invalid_argument);
  EXPECT_THROW(find_cracks(3, std::vector<ContactPair>{{1, 1}}, {}, o), std::invalid_argument);
  EXPECT_THROW(find_cracks(3, std::vector<ContactPair>{{0, 3}}, {}, o), std::invalid_argument);
  o.threshold = 0;
  EXPECT_THROW(find_cracks(3, {}, {}, o), std::invalid_argument);
}

}  // namespace
}  // namespace crumble
