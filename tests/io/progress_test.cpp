#include <gtest/gtest.h>

#include <string>

#include "io/progress.hpp"

namespace crumble {
namespace {

// The line of one update, as printed to a non-terminal stderr (one line per update).
std::string line_of(Progress& p, std::int64_t done) {
  testing::internal::CaptureStderr();
  p.update(done, "strain 0.01");
  return testing::internal::GetCapturedStderr();
}

TEST(Progress, AnExactLengthGivesPercentAndEta) {
  Progress p("1/3 relax", 1000, 1);
  const std::string s = line_of(p, 250);
  if (s.empty()) GTEST_SKIP() << "stderr is a terminal";
  EXPECT_NE(s.find(" 25.0%"), std::string::npos) << s;
  EXPECT_NE(s.find("step 250/1000"), std::string::npos) << s;
  EXPECT_NE(s.find("ETA "), std::string::npos) << s;
  EXPECT_NE(s.find("strain 0.01"), std::string::npos) << s;
}

TEST(Progress, ALimitIsShownAsAnUpperBoundNotAnEta) {
  Progress p("1/3 compress", 1000, 1, true);
  const std::string s = line_of(p, 250);
  if (s.empty()) GTEST_SKIP() << "stderr is a terminal";
  EXPECT_NE(s.find("step 250 (limit 1000)"), std::string::npos) << s;
  EXPECT_NE(s.find("at most "), std::string::npos) << s;
  EXPECT_EQ(s.find("ETA"), std::string::npos) << s;
  EXPECT_EQ(s.find('%'), std::string::npos) << s;
}

TEST(Progress, AMovedLimitIsTheOneShown) {
  // The compression's settle sets a limit of its own when it begins.
  Progress p("1/3 compress", 1000, 1, true);
  p.set_total(50000);
  const std::string s = line_of(p, 2000);
  if (s.empty()) GTEST_SKIP() << "stderr is a terminal";
  EXPECT_NE(s.find("step 2000 (limit 50000)"), std::string::npos) << s;
}

}  // namespace
}  // namespace crumble
