// Fragments: connected pieces of a contact network.
#include <gtest/gtest.h>

#include <vector>

#include "analysis/fragments.hpp"

using namespace crumble;

TEST(Fragments, PiecesOfAKnownNetwork) {
  // ids 10..19: a chain 10-11-12-13, a triangle 14-15-16, a pair 17-18, 19 alone.
  const std::vector<std::int64_t> ids = {10, 11, 12, 13, 14, 15, 16, 17, 18, 19};
  const std::vector<ContactPair> c = {{10, 11}, {12, 11}, {12, 13}, {14, 15}, {15, 16}, {16, 14}, {18, 17}, {17, 18}};
  const auto r = find_fragments(ids, c);
  EXPECT_EQ(r.sizes, (std::vector<std::size_t>{4, 3, 2, 1}));
  EXPECT_EQ(r.count(2), 3u);
  EXPECT_EQ(r.count(4), 1u);
  EXPECT_EQ(r.label[0], r.label[3]);
  EXPECT_EQ(r.label[4], 1);
  EXPECT_EQ(r.label[9], 3);
  EXPECT_NE(r.label[3], r.label[4]);
}

TEST(Fragments, SquareLatticeCutInTwo) {
  // 10 x 10 lattice with nearest-neighbour bonds; remove the vertical bonds between
  // columns 4 and 5 and the periodic ones between 9 and 0: two pieces of 50.
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 100; ++i) ids.push_back(i);
  std::vector<ContactPair> c;
  for (int r = 0; r < 10; ++r)
    for (int k = 0; k < 10; ++k) {
      const int i = r * 10 + k;
      if (r + 1 < 10) c.push_back({i, i + 10});
      if (k != 4 && k != 9) c.push_back({i, i + 1});
    }
  const auto r = find_fragments(ids, c);
  EXPECT_EQ(r.sizes, (std::vector<std::size_t>{50, 50}));
  EXPECT_NE(r.label[4], r.label[5]);
  EXPECT_EQ(r.label[0], r.label[94]);
}

TEST(Fragments, UnknownOrDuplicateIdIsAnError) {
  EXPECT_THROW(find_fragments(std::vector<std::int64_t>{1, 2}, std::vector<ContactPair>{{1, 3}}), std::invalid_argument);
  EXPECT_THROW(find_fragments(std::vector<std::int64_t>{1, 1}, std::vector<ContactPair>{}), std::invalid_argument);
}
