// `crumble analyze` recomputes the crack analysis of a finished run with other
// thresholds; `crumble boxcount` prints one JSON object.
#include <gtest/gtest.h>

#include "support/shell.hpp"

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {
using crumble::test::Cmd;
using crumble::test::slurp;
Cmd sh(const std::string& args) { return crumble::test::crumble_cli(args); }
long json_int(const std::string& text, const std::string& key) {
  const auto p = text.find("\"" + key + "\": ");
  if (p == std::string::npos) return -1;
  return std::stol(text.substr(p + key.size() + 4));
}
}  // namespace

TEST(AnalyzeCommand, RecomputesWithOtherThresholds) {
  const fs::path d = fs::temp_directory_path() / "crumble_analyze";
  fs::remove_all(d);
  fs::create_directories(d);
  crumble::test::short_run(d);
  const auto first = slurp(d / "run" / "summary.json");
  const long broken = json_int(first, "broken_contacts"), before_cut = json_int(first, "crack_powders_before_cut");
  ASSERT_GT(broken, 0) << first;
  // Keep every cluster: all crack powders count.
  auto r = sh("analyze " + (d / "run").string() + " --set analysis.min_cluster=1");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto all = slurp(d / "run" / "summary.json");
  EXPECT_EQ(json_int(all, "crack_powders"), before_cut);
  EXPECT_EQ(json_int(all, "broken_contacts"), broken);  // same snapshots, same contacts
  // Drop every cluster.
  r = sh("analyze " + (d / "run").string() + " --set analysis.min_cluster=1000000");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto none = slurp(d / "run" / "summary.json");
  EXPECT_EQ(json_int(none, "crack_powders"), 0);
  EXPECT_EQ(json_int(none, "crack_clusters"), 0);
  EXPECT_NE(none.find("\"fractal_dimension\": null"), std::string::npos);
  // Only analysis keys may change.
  r = sh("analyze " + (d / "run").string() + " --set contact.chi=3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("analysis"), std::string::npos) << r.out;
}

TEST(AnalyzeCommand, BoxcountPrintsJsonForALine) {
  const fs::path d = fs::temp_directory_path() / "crumble_boxcount";
  fs::create_directories(d);
  std::ofstream f(d / "line.csv");
  f << "x,y\n";
  for (int k = 0; k < 4000; ++k) f << k * 0.00025 << ",0.5\n";
  f.close();
  const auto r = sh("boxcount " + (d / "line.csv").string() + " --domain 0,1,0,1");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto p = r.out.find("\"fractal_dimension\": ");
  ASSERT_NE(p, std::string::npos) << r.out;
  EXPECT_NEAR(std::stod(r.out.substr(p + 21)), 1.0, 0.05);
  EXPECT_EQ(sh("boxcount " + (d / "nothere.csv").string()).code, 2);
}
