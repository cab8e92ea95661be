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

// analysis.crack_reference: a run that records the network at the start of the relaxation
// and a run that records it at the start of fracture, each reanalyzed with the other's
// reference, give the other's analysis exactly (the same trajectory: the fracture ends at
// a fixed strain, so the reference does not change when it stops).
TEST(AnalyzeCommand, CrackReferenceOfAnotherStageEqualsTheRunWithIt) {
  const fs::path d = fs::temp_directory_path() / "crumble_analyze_reference";
  fs::remove_all(d);
  fs::create_directories(d);
  const auto cs = crumble::test::short_case(d, "end = \"strain\"\n").string();
  const auto a = d / "a", b = d / "b";
  ASSERT_EQ(sh("run " + cs + " --out " + a.string()).code, 0);
  ASSERT_EQ(sh("run " + cs + " --out " + b.string() +
               " --set analysis.crack_reference=relax").code, 0);
  const auto sa = slurp(a / "summary.json"), sb = slurp(b / "summary.json");
  ASSERT_GT(json_int(sb, "broken_contacts"), 0) << sb;
  // P_0 = 4 P_e and the adhesion make new contacts in the relaxation: other networks.
  ASSERT_NE(json_int(sa, "initial_contacts"), json_int(sb, "initial_contacts"));
  const char* keys[] = {"initial_contacts", "broken_contacts", "crack_powders", "crack_clusters", "fragments"};
  auto r = sh("analyze " + a.string() + " --set analysis.crack_reference=relax");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto ra = slurp(a / "summary.json");
  for (const char* k : keys) EXPECT_EQ(json_int(ra, k), json_int(sb, k)) << k;
  EXPECT_NE(slurp(a / "log.txt").find("those of checkpoint_end_compress.bin"), std::string::npos);
  r = sh("analyze " + b.string() + " --set analysis.crack_reference=fracture");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rb = slurp(b / "summary.json");
  for (const char* k : keys) EXPECT_EQ(json_int(rb, k), json_int(sa, k)) << k;
  // Without the checkpoint the reference needs, the error names it and changes nothing.
  fs::remove(a / "checkpoint_end_compress.bin");
  r = sh("analyze " + a.string() + " --set analysis.crack_reference=relax");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("checkpoint_end_compress.bin"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(a / "summary.json"), ra);
}

// A run without a relaxation stage has no network at its start to read.
TEST(AnalyzeCommand, CrackReferenceWithoutThatStageIsAnError) {
  const fs::path d = fs::temp_directory_path() / "crumble_analyze_noreference";
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "case.toml") << R"(
[sample]
nx = 10
ny = 10
[[stage]]
type = "compress"
settle = "none"  # the settle has tests of its own (compress_test.cpp); here it would double the stage
max_time = 0.001
[[stage]]
type = "fracture"
max_strain = 0.02
end = "strain"
)";
  ASSERT_EQ(sh("run " + (d / "case.toml").string() + " --out " + (d / "run").string()).code, 0);
  const auto r = sh("analyze " + (d / "run").string() + " --set analysis.crack_reference=relax");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("analysis.crack_reference"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no 'relax' stage"), std::string::npos) << r.out;
}

TEST(AnalyzeCommand, PackingMeasuresReadTheRelaxationsEnd) {
  // The run measured the packing as the fracture began (in memory); analyze reads it
  // from checkpoint_end_relax.bin: the same numbers, and its thresholds apply.
  const fs::path d = fs::temp_directory_path() / "crumble_analyze_packing";
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path run = crumble::test::short_run(d);
  const auto first = slurp(run / "summary.json");
  const char* keys[] = {"psi6_global",        "psi6_local",          "crystalline_fraction", "local_free_area_mean",
                        "local_free_area_sd", "large_hole_fraction", "order_powders"};
  ASSERT_GT(crumble::test::json_number(first, "order_powders"), 0) << first;
  auto r = sh("analyze " + run.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto again = slurp(run / "summary.json");
  for (const char* k : keys) EXPECT_EQ(crumble::test::json_number(again, k), crumble::test::json_number(first, k)) << k;
  r = sh("analyze " + run.string() + " --set analysis.crystal_psi6=0 --set analysis.large_hole=1");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto set = slurp(run / "summary.json");
  EXPECT_EQ(crumble::test::json_number(set, "crystalline_fraction"), 1.0);  // every |psi_6| > 0
  EXPECT_EQ(crumble::test::json_number(set, "large_hole_fraction"), 0.0);   // no cell is all free
  EXPECT_EQ(crumble::test::json_number(set, "psi6_global"), crumble::test::json_number(first, "psi6_global"));
  // Without the packing's checkpoint the keys are null.
  fs::remove(run / "checkpoint_end_relax.bin");
  r = sh("analyze " + run.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(slurp(run / "summary.json").find("\"psi6_global\": null"), std::string::npos);
}

TEST(AnalyzeCommand, MotionIsRecomputedFromTheEndCheckpointsOrKept) {
  // The relaxation's and the whole fracture's D2_min come again from the end checkpoints
  // (the same numbers; a threshold of 0 counts every powder with any non-affine motion);
  // the windows that only the running stage knew (before the peak, the fracture's
  // modulus) are kept from summary.json.
  const fs::path d = fs::temp_directory_path() / "crumble_analyze_motion";
  fs::remove_all(d);
  fs::create_directories(d);
  const fs::path run = crumble::test::short_run(d);
  const auto first = slurp(run / "summary.json");
  const char* again_keys[] = {"d2min_relax_mean",      "d2min_relax_p95",           "d2min_fracture_mean",
                              "d2min_fracture_median", "d2min_prepeak_mean",        "d2min_prepeak_rearranging",
                              "nonaffine_relax_rms",   "nonaffine_fracture_rms",    "nonaffine_fracture_corr_length",
                              "nonaffine_prepeak_rms", "wall_seconds",              "threads"};
  ASSERT_GT(crumble::test::json_number(first, "nonaffine_fracture_rms"), 0) << first;
  // The run's own commit and host stay (here: as if an older binary had made it); the
  // analysing binary is named beside them.
  const auto c = first.find("\"crumble_commit\": \"") + 19, h = first.find("\"host_cpu\": \"") + 13;
  ASSERT_LT(c, h);
  const std::string older =
      first.substr(0, c) + "Z" + first.substr(c + 1, h - c - 1) + "Host, with a comma: " + first.substr(h);
  std::ofstream(run / "summary.json") << older;
  auto r = sh("analyze " + run.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto again = slurp(run / "summary.json");
  for (const char* k : again_keys)
    EXPECT_EQ(crumble::test::json_number(again, k), crumble::test::json_number(first, k)) << k;
  EXPECT_NE(again.find("\"crumble_commit\": \"Z"), std::string::npos) << again;
  EXPECT_NE(again.find("\"host_cpu\": \"Host, with a comma: "), std::string::npos) << again;
  EXPECT_NE(again.find("\"analyzed_by_commit\": \""), std::string::npos) << again;
  r = sh("analyze " + run.string() + " --set analysis.d2min_threshold=0");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto set = slurp(run / "summary.json");
  EXPECT_EQ(crumble::test::json_number(set, "d2min_fracture_rearranging"), 1.0);
  EXPECT_EQ(crumble::test::json_number(set, "d2min_prepeak_rearranging"),
            crumble::test::json_number(first, "d2min_prepeak_rearranging"));  // kept, not recomputed
}
