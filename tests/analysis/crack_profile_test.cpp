// Crack height profile: shares per height band, exact for known layouts.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "analysis/crack_profile.hpp"

using namespace crumble;

TEST(CrackProfile, EvenlySpacedCracksFillEveryBandEqually) {
  // 100 powders at y = 0 .. 99, all kept: 10 per tenth of the height (the top powder,
  // at u = 1, counts in the highest band).
  std::vector<double> y;
  for (int i = 0; i < 100; ++i) y.push_back(0.5 + i);
  const std::vector<std::uint8_t> kept(100, 1);
  const auto s = crack_height_profile(y, kept);
  ASSERT_EQ(s.size(), 10u);
  for (std::size_t b = 0; b < 9; ++b) EXPECT_DOUBLE_EQ(s[b], 0.1) << "band " << b;
  EXPECT_DOUBLE_EQ(s[9], 0.1);
}

TEST(CrackProfile, FailureAlongTheBottomLandsInTheLowestBand) {
  // Heights span 0..1 through the uncracked powders; the cracks sit in the lowest 5 %
  // (3 powders), one in the middle band.
  const std::vector<double> y = {0.0, 1.0, 0.01, 0.02, 0.04, 0.55, 0.3};
  const std::vector<std::uint8_t> kept = {0, 0, 1, 1, 1, 1, 0};
  const auto s = crack_height_profile(y, kept, 4);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_DOUBLE_EQ(s[0], 0.75);
  EXPECT_DOUBLE_EQ(s[1], 0.0);
  EXPECT_DOUBLE_EQ(s[2], 0.25);
  EXPECT_DOUBLE_EQ(s[3], 0.0);
}

TEST(CrackProfile, NoCracksGiveAnEmptyProfileAndBadInputsAreRefused) {
  EXPECT_TRUE(crack_height_profile(std::vector<double>{0.0, 1.0}, std::vector<std::uint8_t>{0, 0}).empty());
  EXPECT_TRUE(crack_height_profile(std::vector<double>{}, std::vector<std::uint8_t>{}).empty());
  EXPECT_THROW(crack_height_profile(std::vector<double>{0.0}, std::vector<std::uint8_t>{1, 1}), std::invalid_argument);
  EXPECT_THROW(crack_height_profile(std::vector<double>{0.0}, std::vector<std::uint8_t>{1}, 0), std::invalid_argument);
  // A single height: everything in the lowest band.
  const auto s = crack_height_profile(std::vector<double>{2.0, 2.0}, std::vector<std::uint8_t>{1, 1}, 3);
  EXPECT_EQ(s, (std::vector<double>{1.0, 0.0, 0.0}));
}
