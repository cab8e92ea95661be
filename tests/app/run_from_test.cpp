// `crumble run --from RUN/checkpoint_end_STAGE.bin --out NEW`: a new run that continues
// another run's checkpoint with its config. Unchanged, it ends with the source run's
// files; --set may change the stages still to run, and is refused, naming the key, for
// anything that made the checkpoint.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <regex>

#include "support/shell.hpp"

namespace fs = std::filesystem;

namespace {
using crumble::test::slurp;
crumble::test::Cmd sh(const std::string& args) { return crumble::test::crumble_cli(args); }

const char* source_case = R"(
[sample]
nx = 10
ny = 10
delta = 1.0
seed = 4
[contact]
chi = 2.0
branch = "unloading"
[[stage]]
type = "compress"
settle = "none"  # the settle has tests of its own (compress_test.cpp); here it would double the stage
max_time = 0.0006
[[stage]]
type = "relax"
cycles = 0.5
gamma0 = 0.01
[[stage]]
type = "fracture"
max_strain = 0.04
end = "strain"
[output]
timeseries_every = 200
checkpoint_every = 0
snapshot_every = 4000
)";

std::string no_wall_times(std::string s) {
  return std::regex_replace(s, std::regex("\"wall_seconds\": [^,\\n}]*"), "\"wall_seconds\": -");
}

// The source run (made once per test process).
const fs::path& source() {
  static const fs::path src = [] {
    const auto d = crumble::test::scratch_dir("crumble_from", "source");
    std::ofstream(d / "case.toml") << source_case;
    const auto r = sh("run " + (d / "case.toml").string() + " --out " + (d / "run").string() + " --threads 1");
    EXPECT_EQ(r.code, 0) << r.out;
    return d / "run";
  }();
  return src;
}
}  // namespace

TEST(RunFrom, UnchangedBranchEndsWithTheSourceRunsFiles) {
  const auto& src = source();
  const auto d = crumble::test::scratch_dir("crumble_from", "same");
  for (const std::string stage : {"compress", "relax"}) {
    const auto out = d / stage;
    const auto r = sh("run --from " + (src / ("checkpoint_end_" + stage + ".bin")).string() + " --out " +
                      out.string() + " --threads 1");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(no_wall_times(slurp(out / "summary.json")), no_wall_times(slurp(src / "summary.json"))) << stage;
    for (const char* f : {"timeseries.csv", "fracture_progress.csv", "snapshots.pvd"})
      EXPECT_TRUE(slurp(out / f) == slurp(src / f)) << stage << ": " << f << " differs";
    for (const auto& e : fs::directory_iterator(src / "snapshots"))
      EXPECT_TRUE(slurp(out / "snapshots" / e.path().filename()) == slurp(e.path()))
          << stage << ": " << e.path().filename() << " differs";
    EXPECT_NE(slurp(out / "log.txt").find("branched from " + (src / ("checkpoint_end_" + stage + ".bin")).string()),
              std::string::npos);
  }
}

TEST(RunFrom, ChangesTheStagesStillToRun) {
  const auto& src = source();
  const auto out = crumble::test::scratch_dir("crumble_from", "longer") / "run";
  const auto r = sh("run --from " + (src / "checkpoint_end_relax.bin").string() + " --out " + out.string() +
                    " --threads 1 --set stage.fracture.max_strain=0.06");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto a = slurp(src / "summary.json"), b = slurp(out / "summary.json");
  using crumble::test::json_number;
  // The first two stages are the source's; the fracture ran on to strain 0.06 (0.04 there).
  EXPECT_EQ(json_number(b, "dt"), json_number(a, "dt"));
  EXPECT_EQ(json_number(b, "particles"), json_number(a, "particles"));
  EXPECT_NE(slurp(out / "log.txt").find("stage fracture ended: strain limit 0.06 reached"), std::string::npos)
      << slurp(out / "log.txt");
  EXPECT_NE(slurp(out / "config.toml").find("max_strain = 0.06"), std::string::npos);
  // Its progress rows begin with the source's (the same steps up to strain 0.04), but
  // for the source's last, the stage-end row.
  auto pa = slurp(src / "fracture_progress.csv");
  pa.erase(pa.rfind('\n', pa.size() - 2) + 1);
  const auto pb = slurp(out / "fracture_progress.csv");
  ASSERT_GT(pb.size(), pa.size());
  EXPECT_EQ(pb.substr(0, pa.size()), pa);
  EXPECT_GE(std::count(pa.begin(), pa.end(), '\n'), 4);
}

// A source written by an older build (fracture_progress.csv without the last five
// columns, the non-affine motion's): the branch widens the header on resume, so its rows
// line up with it and equal the source's own.
TEST(RunFrom, WidensAnOlderBuildsProgressHeader) {
  const auto& src = source();
  const auto d = crumble::test::scratch_dir("crumble_from", "old_header");
  fs::copy(src, d / "src", fs::copy_options::recursive);
  const std::string rows = slurp(src / "fracture_progress.csv");
  const std::string header = rows.substr(0, rows.find('\n'));
  const std::string tail = ",d2min_mean,d2min_median,d2min_p95,rearranging_fraction,d2min_corr_length";
  ASSERT_EQ(header.substr(header.size() - tail.size()), tail);
  std::ofstream(d / "src" / "fracture_progress.csv") << header.substr(0, header.size() - tail.size()) << "\n";
  const auto out = d / "run";
  const auto r = sh("run --from " + (d / "src" / "checkpoint_end_relax.bin").string() + " --out " + out.string() +
                    " --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(slurp(out / "fracture_progress.csv"), rows);
}

TEST(RunFrom, RefusesWhatWouldChangeTheCheckpointsPast) {
  const auto& src = source();
  const auto d = crumble::test::scratch_dir("crumble_from", "refused");
  const std::string from = " --from " + (src / "checkpoint_end_relax.bin").string() + " --out " + (d / "x").string();
  const auto chi = sh("run" + from + " --set contact.chi=3");
  EXPECT_EQ(chi.code, 2);
  EXPECT_NE(chi.out.find("'contact.chi' would change how the checkpoint was made"), std::string::npos) << chi.out;
  EXPECT_NE(chi.out.find("stages still to run (fracture)"), std::string::npos) << chi.out;
  const auto relax = sh("run" + from + " --set stage.relax.cycles=2");
  EXPECT_EQ(relax.code, 2);
  EXPECT_NE(relax.out.find("'stage.relax.cycles' would change stage 2 (relax)"), std::string::npos) << relax.out;
  EXPECT_FALSE(fs::exists(d / "x"));  // nothing written
  const auto no_out = sh("run --from " + (src / "checkpoint_end_relax.bin").string());
  EXPECT_EQ(no_out.code, 2);
  EXPECT_NE(no_out.out.find("--from needs --out DIR"), std::string::npos) << no_out.out;
  const auto not_ckpt = sh("run --from " + (src / "config.toml").string() + " --out " + (d / "y").string());
  EXPECT_EQ(not_ckpt.code, 2);
  EXPECT_NE(not_ckpt.out.find("not a crumble checkpoint"), std::string::npos) << not_ckpt.out;
  // analysis.* and output.* may change.
  const auto ok = sh("run" + from + " --threads 1 --set analysis.min_cluster=3 --set output.timeseries_every=500");
  EXPECT_EQ(ok.code, 0) << ok.out;
}

TEST(RunFrom, NamesTheSourceValuesThatDifferFromTheDefaults) {
  // A --from run keeps its source's config: the log names the values of the stages still
  // to run that differ from this build's defaults, except those --set changes.
  const auto& src = source();
  const auto d = crumble::test::scratch_dir("crumble_from", "kept");
  const auto r = sh("run --from " + (src / "checkpoint_end_compress.bin").string() + " --out " + (d / "a").string() +
                    " --threads 1 --set stage.fracture.max_strain=0.03");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto log = slurp(d / "a" / "log.txt");
  const auto at = log.find("kept from the source's config, where this build's defaults differ: ");
  ASSERT_NE(at, std::string::npos) << log;
  const auto line = log.substr(at, log.find('\n', at) - at);
  EXPECT_NE(line.find("stage.relax.gamma0 = 0.01 (default 0.0235)"), std::string::npos) << line;
  EXPECT_NE(line.find("stage.fracture.end = \"strain\" (default \"drop_or_saturation\")"), std::string::npos) << line;
  EXPECT_EQ(line.find("max_strain"), std::string::npos) << line;  // changed by --set
  EXPECT_EQ(line.find("cycles"), std::string::npos) << line;      // 0.5, the default
  // From the relaxation's end, the relaxation is past: only the fracture's values.
  const auto q = sh("run --from " + (src / "checkpoint_end_relax.bin").string() + " --out " + (d / "b").string() +
                    " --threads 1");
  ASSERT_EQ(q.code, 0) << q.out;
  const auto logb = slurp(d / "b" / "log.txt");
  EXPECT_EQ(logb.find("stage.relax."), std::string::npos) << logb;
  EXPECT_NE(logb.find("stage.fracture.max_strain = 0.04 (default 0.3)"), std::string::npos) << logb;
}

TEST(RunFrom, BoundaryKeysChangeOnlyBeforeTheLayersArePicked) {
  const auto& src = source();
  const auto d = crumble::test::scratch_dir("crumble_from", "boundary");
  const auto r = sh("run --from " + (src / "checkpoint_end_compress.bin").string() + " --out " + (d / "a").string() +
                    " --threads 1 --set boundary.mirror=true");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(slurp(d / "a" / "log.txt").find("boundary.mirror: the sample turned upside down"), std::string::npos);
  const auto q = sh("run --from " + (src / "checkpoint_end_relax.bin").string() + " --out " + (d / "b").string() +
                    " --threads 1 --set boundary.mirror=true");
  EXPECT_EQ(q.code, 2) << q.out;
  EXPECT_NE(q.out.find("'boundary.mirror' would change how the checkpoint was made"), std::string::npos) << q.out;
}
