// `crumble bench --from`: a run's checkpoint timed through its next stage, the run
// directory only read; errors name the checkpoint.
#include <gtest/gtest.h>

#include "core/host.hpp"
#include "core/version.hpp"

#include "support/shell.hpp"

#include <filesystem>
#include <fstream>
#include <map>

namespace fs = std::filesystem;

namespace {
using crumble::test::Cmd;
Cmd sh(const std::string& args) { return crumble::test::crumble_cli(args); }
std::string json_field(const std::string& text, const std::string& key) {
  const auto p = text.find("\"" + key + "\": ");
  if (p == std::string::npos) return "";
  const auto b = p + key.size() + 4;
  return text.substr(b, text.find_first_of(",}", b) - b);
}
// Name -> (size, mtime) of every file under d.
std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> listing(const fs::path& d) {
  std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> m;
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (e.is_regular_file()) m[e.path().string()] = {e.file_size(), e.last_write_time()};
  return m;
}
}  // namespace

TEST(BenchCommand, FromACheckpointTimesItsNextStageAndLeavesTheRun) {
  const fs::path d = fs::temp_directory_path() / "crumble_bench_from";
  fs::remove_all(d);
  fs::create_directories(d);
  const auto run = crumble::test::short_run(d);
  const auto before = listing(run);
  const auto r = sh("bench --from " + (run / "checkpoint_end_relax.bin").string() +
                    " --steps 200 --warmup 50 --threads 1 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json_field(r.out, "stage"), "\"fracture\"") << r.out;
  EXPECT_EQ(json_field(r.out, "steps"), "200") << r.out;
  EXPECT_EQ(json_field(r.out, "particles"), "196") << r.out;
  EXPECT_EQ(json_field(r.out, "same_stage"), "true") << r.out;
  EXPECT_GT(std::stod(json_field(r.out, "particle_steps_per_second")), 0.0) << r.out;
  // The host and the build beside the figure.
  EXPECT_EQ(json_field(r.out, "cpu_family"), std::to_string(crumble::host_cpu().family)) << r.out;
  EXPECT_EQ(json_field(r.out, "cpu"), "\"" + crumble::host_cpu().name + "\"") << r.out;
  EXPECT_EQ(json_field(r.out, "crumble_commit"), std::string("\"") + crumble::build_commit() + "\"") << r.out;
  EXPECT_EQ(listing(run), before) << "the bench wrote into the run directory";
  // More steps than the stage has: it says that the rate mixes stages.
  const auto all = sh("bench --from " + (run / "checkpoint_end_compress.bin").string() +
                      " --steps 100000000 --warmup 0 --threads 1 --json");
  ASSERT_EQ(all.code, 0) << all.out;
  EXPECT_EQ(json_field(all.out, "stage"), "\"relax\"") << all.out;
  EXPECT_EQ(json_field(all.out, "same_stage"), "false") << all.out;
  // Nothing left to time, and a checkpoint without its config.
  const auto done = sh("bench --from " + (run / "checkpoint_end_fracture.bin").string());
  EXPECT_EQ(done.code, 2) << done.out;
  EXPECT_NE(done.out.find("no stage left"), std::string::npos) << done.out;
  fs::copy_file(run / "checkpoint_end_relax.bin", d / "lonely.bin");
  const auto lonely = sh("bench --from " + (d / "lonely.bin").string());
  EXPECT_EQ(lonely.code, 2) << lonely.out;
  EXPECT_NE(lonely.out.find("no config.toml"), std::string::npos) << lonely.out;
}
