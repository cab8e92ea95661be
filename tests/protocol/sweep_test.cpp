// Sweeps: a tiny grid run serially and on 2 MPI ranks gives the same table; finished
// runs are kept (and --tables-only tabulates them without running the rest); bad sweep
// files are refused with the key named; a failed run is named, makes the sweep exit 1 and
// is retried by the same command; every example sweep loads and its points validate.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "core/parameters.hpp"
#include "io/config.hpp"
#include "protocol/sweep.hpp"
#include "protocol/validate.hpp"
#include "support/shell.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <regex>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using crumble::test::slurp;

namespace {
const char* tiny_base = R"(
[sample]
nx = 12
ny = 12
[contact]
chi = 1.0
[[stage]]
type = "compress"
settle = "none"  # the settle has tests of its own (compress_test.cpp); here it would double the stage
max_time = 0.002
[[stage]]
type = "relax"
cycles = 0.5
[[stage]]
type = "fracture"
max_strain = 0.03
[output]
timeseries_every = 1000
checkpoint_every = 0
)";

using crumble::test::Cmd;
Cmd sh(const std::string& cmd) { return crumble::test::shell(cmd); }

fs::path setup(const std::string& name) {
  const fs::path d = crumble::test::scratch_dir("crumble_sweep", name);
  std::ofstream(d / "base.toml") << tiny_base;
  std::ofstream(d / "sweep.toml") << "base = \"base.toml\"\nchi = [1.0, 3.0]\ndelta = [0.0, 2.0]\nseeds = [5]\n"
                                     "threads_per_run = 1\n[set]\n\"stage.relax.gamma0\" = 0.01\n";
  return d;
}

// sweep.csv without its wall_seconds column (the only one that depends on the machine).
std::string table(const fs::path& p) {
  std::ifstream in(p);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}
}  // namespace

TEST(Sweep, SerialAndTwoMpiRanksGiveTheSameTable) {
  const auto d = setup("mpi");
  const std::string exe = CRUMBLE_BINARY;
  const auto serial = sh(exe + " sweep " + (d / "sweep.toml").string() + " --out " + (d / "serial").string() + " --no-figures");
  ASSERT_EQ(serial.code, 0) << serial.out;
  const auto t = table(d / "serial" / "sweep.csv");
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 5) << t;  // header + 2 x 2 runs
  EXPECT_EQ(t.find("failed"), std::string::npos) << t;
  EXPECT_NE(t.find("chi1_delta2_seed5"), std::string::npos) << t;
  EXPECT_TRUE(fs::exists(d / "serial" / "breakpoints.csv"));
  // summary.csv: one row per (chi, Delta) with n, mean, sd of each quantity; one seed here.
  std::ifstream sm(d / "serial" / "summary.csv");
  std::string head, row;
  std::getline(sm, head);
  EXPECT_EQ(head.rfind("chi,delta,fractal_dimension_n,fractal_dimension_mean,fractal_dimension_sd", 0), 0u) << head;
  int rows = 0;
  while (std::getline(sm, row)) ++rows;
  EXPECT_EQ(rows, 4);
  const auto mpi = sh(crumble::test::mpirun_command() + exe + " sweep " + (d / "sweep.toml").string() +
                      " --out " + (d / "mpi").string() + " --no-figures");
  ASSERT_EQ(mpi.code, 0) << mpi.out;
  EXPECT_EQ(t, table(d / "mpi" / "sweep.csv"));
  // Both ranks worked.
  EXPECT_NE(mpi.out.find("[sweep rank 0]"), std::string::npos) << mpi.out;
  EXPECT_NE(mpi.out.find("[sweep rank 1]"), std::string::npos) << mpi.out;
}

TEST(Sweep, FinishedRunsAreKeptAndBadKeysRefused) {
  const auto d = setup("resume");
  const std::string exe = CRUMBLE_BINARY;
  ASSERT_EQ(sh(exe + " sweep " + (d / "sweep.toml").string() + " --out " + (d / "o").string() + " --no-figures").code, 0);
  const auto again = sh(exe + " sweep " + (d / "sweep.toml").string() + " --out " + (d / "o").string() + " --no-figures");
  ASSERT_EQ(again.code, 0);
  std::size_t kept = 0;
  for (std::size_t p = again.out.find("already done"); p != std::string::npos; p = again.out.find("already done", p + 1)) ++kept;
  EXPECT_EQ(kept, 4u) << again.out;
  // --tables-only starts no run: a run without its summary is "pending" (not "failed").
  fs::remove(d / "o" / "chi3_delta2_seed5" / "summary.json");
  const auto tab = sh(exe + " sweep " + (d / "sweep.toml").string() + " --out " + (d / "o").string() +
                      " --tables-only --no-figures");
  ASSERT_EQ(tab.code, 0) << tab.out;
  EXPECT_NE(tab.out.find("tables of 3 of 4 runs (the others pending)"), std::string::npos) << tab.out;
  const auto t = slurp(d / "o" / "sweep.csv");
  EXPECT_NE(t.find("chi3_delta2_seed5,pending"), std::string::npos) << t;
  EXPECT_EQ(t.find("failed"), std::string::npos) << t;
  EXPECT_FALSE(fs::exists(d / "o" / "chi3_delta2_seed5" / "summary.json"));
  const auto none = sh(exe + " sweep " + (d / "sweep.toml").string() + " --out " + (d / "empty").string() + " --tables-only");
  ASSERT_EQ(none.code, 0) << none.out;
  EXPECT_NE(none.out.find("tables of 0 of 4 runs"), std::string::npos) << none.out;
  EXPECT_FALSE(fs::exists(d / "empty" / "figures"));
  std::ofstream(d / "bad.toml") << "base = \"base.toml\"\nchi = [1.0]\ndeltas = [0.0]\n";
  const auto bad = sh(exe + " sweep " + (d / "bad.toml").string() + " --no-figures");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("'deltas'"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("delta"), std::string::npos) << bad.out;
  std::ofstream(d / "bad2.toml") << "base = \"base.toml\"\nchi = [1.0]\ndelta = [0.0]\n[set]\n\"contact.chii\" = 2\n";
  const auto bad2 = sh(exe + " sweep " + (d / "bad2.toml").string() + " --no-figures");
  EXPECT_EQ(bad2.code, 2);
  EXPECT_NE(bad2.out.find("contact.chi"), std::string::npos) << bad2.out;
}

TEST(Sweep, MeanSdAndBootstrapOfTheBreakpoint) {
  const auto m = crumble::mean_sd({1.0, 2.0, 3.0, 6.0});
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.sd, std::sqrt(14.0 / 3.0), 1e-12);
  EXPECT_EQ(crumble::mean_sd({4.0}).sd, 0.0);
  // Seeds that agree: every resample gives the exact kink of y = 0.1 + 0.02 max(0, x - 1).
  std::map<double, std::vector<double>> exact, noisy;
  const double xs[] = {0, 0.5, 1, 1.5, 2, 3, 4, 5};
  for (double x : xs) {
    const double y = 0.1 + 0.02 * std::max(0.0, x - 1.0);
    exact[x] = {y, y, y};
    noisy[x] = {y - 0.002, y, y + 0.002};
  }
  const auto b = crumble::bootstrap_breakpoint(exact, 200, 1);
  ASSERT_EQ(b.size(), 200u);
  for (double v : b) EXPECT_NEAR(v, 1.0, 1e-9);
  // Seeds that scatter: the kink still found on average, with a spread, the same for the same seed.
  const auto c = crumble::bootstrap_breakpoint(noisy, 500, 7);
  const auto cm = crumble::mean_sd(c);
  EXPECT_NEAR(cm.mean, 1.0, 0.3);
  EXPECT_GT(cm.sd, 0.01);
  EXPECT_EQ(c, crumble::bootstrap_breakpoint(noisy, 500, 7));
}

TEST(Sweep, AFailedRunIsNamedTheSweepExitsOneAndTheSameCommandRetriesIt) {
  const auto d = setup("failed");
  const std::string exe = CRUMBLE_BINARY;
  const fs::path bad = d / "o" / "chi1_delta0_seed5";
  fs::create_directories(bad);
  std::ofstream(bad / "checkpoint.bin") << "not a checkpoint";  // its resume is refused (exit 2)
  const std::string cmd = exe + " sweep " + (d / "sweep.toml").string() + " --out " + (d / "o").string() + " --no-figures";
  const auto first = sh(cmd);
  EXPECT_EQ(first.code, 1) << first.out;
  EXPECT_NE(first.out.find("chi1_delta0_seed5 FAILED (exit 2)"), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("1 of 4 runs failed: chi1_delta0_seed5;"), std::string::npos) << first.out;
  const auto t = table(d / "o" / "sweep.csv");
  EXPECT_NE(t.find("chi1_delta0_seed5,failed"), std::string::npos) << t;
  EXPECT_NE(t.find("chi3_delta2_seed5,done"), std::string::npos) << t;
  fs::remove(bad / "checkpoint.bin");
  const auto second = sh(cmd);
  EXPECT_EQ(second.code, 0) << second.out;
  EXPECT_NE(second.out.find("chi1_delta0_seed5 done"), std::string::npos) << second.out;
  EXPECT_EQ(table(d / "o" / "sweep.csv").find("failed"), std::string::npos);
}

// from = another sweep's directory: every run continues that sweep's run of the same name
// from a stage-end checkpoint. Unchanged, the table is the source's; with a later stage
// changed, the earlier stages' records stay the source's.
TEST(Sweep, FromAnotherSweepsCheckpoints) {
  const auto d = setup("from");
  const std::string exe = CRUMBLE_BINARY;
  ASSERT_EQ(sh(exe + " sweep " + (d / "sweep.toml").string() + " --out " + (d / "src").string() + " --no-figures").code, 0);
  const std::string grid = "chi = [1.0, 3.0]\ndelta = [0.0, 2.0]\nseeds = [5]\nthreads_per_run = 1\n";
  std::ofstream(d / "same.toml") << "from = \"src\"\nfrom_checkpoint = \"checkpoint_end_compress.bin\"\n" << grid
                                 << "[set]\n\"stage.relax.gamma0\" = 0.01\n";
  const auto same = sh(exe + " sweep " + (d / "same.toml").string() + " --out " + (d / "same").string() + " --no-figures");
  ASSERT_EQ(same.code, 0) << same.out;
  EXPECT_EQ(table(d / "same" / "sweep.csv"), table(d / "src" / "sweep.csv"));
  EXPECT_NE(slurp(d / "same" / "chi3_delta2_seed5" / "log.txt").find("branched from " + (d / "src").string()),
            std::string::npos);
  std::ofstream(d / "longer.toml") << "from = \"src\"\nfrom_checkpoint = \"checkpoint_end_relax.bin\"\n" << grid
                                   << "[set]\n\"stage.fracture.max_strain\" = 0.05\n";
  const auto longer = sh(exe + " sweep " + (d / "longer.toml").string() + " --out " + (d / "longer").string() + " --no-figures");
  ASSERT_EQ(longer.code, 0) << longer.out;
  const std::regex stage("\\{\"type\": \"(\\w+)\", \"steps\": (\\d+)");
  auto steps = [&](const fs::path& s) {
    std::vector<std::string> out;
    const auto text = slurp(s);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), stage); it != std::sregex_iterator(); ++it)
      out.push_back((*it)[1].str() + " " + (*it)[2].str());
    return out;
  };
  const auto a = steps(d / "src" / "chi1_delta0_seed5" / "summary.json");
  const auto b = steps(d / "longer" / "chi1_delta0_seed5" / "summary.json");
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(a[0], b[0]);  // compression and relaxation: the source's
  EXPECT_EQ(a[1], b[1]);
  EXPECT_NE(a[2], b[2]);  // the fracture ran on to 0.05 (0.03 there)
  // The sweep file's errors name the keys.
  std::ofstream(d / "both.toml") << "base = \"base.toml\"\nfrom = \"src\"\nfrom_checkpoint = \"x.bin\"\n" << grid;
  const auto both = sh(exe + " sweep " + (d / "both.toml").string() + " --no-figures");
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.out.find("'base' and 'from' exclude each other"), std::string::npos) << both.out;
  std::ofstream(d / "nock.toml") << "from = \"src\"\n" << grid;
  const auto nock = sh(exe + " sweep " + (d / "nock.toml").string() + " --no-figures");
  EXPECT_EQ(nock.code, 2);
  EXPECT_NE(nock.out.find("'from' needs 'from_checkpoint'"), std::string::npos) << nock.out;
  std::ofstream(d / "nodir.toml") << "from = \"missing\"\nfrom_checkpoint = \"x.bin\"\n" << grid;
  const auto nodir = sh(exe + " sweep " + (d / "nodir.toml").string() + " --no-figures");
  EXPECT_EQ(nodir.code, 2);
  EXPECT_NE(nodir.out.find("is not a directory"), std::string::npos) << nodir.out;
}

// A path the system refuses to look up (here a name longer than NAME_MAX) is the sweep
// file's error, named, not a crash (found by fuzz_sweep).
TEST(Sweep, ABaseOrFromNameTheSystemRefusesIsAConfigError) {
  const auto d = setup("long_name");
  const std::string name(300, 'f');
  std::ofstream(d / "long_base.toml") << "base = \"" << name << ".toml\"\nchi = [1.0]\ndelta = [0.0]\n";
  try {
    crumble::load_sweep((d / "long_base.toml").string(), (d / "o").string());
    FAIL() << "no error";
  } catch (const crumble::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("base config"), std::string::npos) << m;
    EXPECT_NE(m.find("too long"), std::string::npos) << m;
  }
  std::ofstream(d / "long_from.toml") << "from = \"" << name << "\"\nfrom_checkpoint = \"checkpoint_end_relax.bin\"\n"
                                         "chi = [1.0]\ndelta = [0.0]\n";
  EXPECT_THROW(crumble::load_sweep((d / "long_from.toml").string(), (d / "o").string()), crumble::ConfigError);
}

// threads_per_run and parallel are whole numbers in their ranges: a float (cast to int it
// would be undefined past the range of int, found by fuzz_sweep), a string or a number
// out of range is an error that names the key and the range.
TEST(Sweep, ACountThatIsNotAWholeNumberInRangeIsAConfigError) {
  const auto d = setup("counts");
  auto message = [&](const std::string& line) -> std::string {
    std::ofstream(d / "c.toml") << "base = \"base.toml\"\nchi = [1.0]\ndelta = [0.0]\n" << line << "\n";
    try {
      crumble::load_sweep((d / "c.toml").string(), (d / "o").string());
    } catch (const crumble::ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message("threads_per_run = 1.2e49").find("threads_per_run = 1.2e+49 must be a whole number in [1, 1024]"),
            std::string::npos) << message("threads_per_run = 1.2e49");
  EXPECT_NE(message("threads_per_run = 2.5").find("whole number in [1, 1024]"), std::string::npos);
  EXPECT_NE(message("threads_per_run = 0").find("threads_per_run = 0 must be"), std::string::npos);
  EXPECT_NE(message("threads_per_run = \"4\"").find("threads_per_run = 4 must be"), std::string::npos);
  EXPECT_NE(message("parallel = -1").find("parallel = -1 must be a whole number in [0, 4096]"), std::string::npos);
  EXPECT_NE(message("parallel = 9999999999").find("parallel = 9999999999 must be"), std::string::npos);
  const auto ok = [&] {
    std::ofstream(d / "c.toml") << "base = \"base.toml\"\nchi = [1.0]\ndelta = [0.0]\nthreads_per_run = 3\nparallel = 2\n";
    return crumble::load_sweep((d / "c.toml").string(), (d / "o").string());
  }();
  EXPECT_EQ(ok.threads_per_run, 3);
  EXPECT_EQ(ok.parallel, 2);
}

TEST(Sweep, EveryExampleSweepLoadsAndEachPointIsAValidCase) {
  // examples/sweep/*.toml: the plan loads, and its base with [set] and the points' chi,
  // Delta and seed pass the run's validation (a bad key or range would stop a study late).
  const fs::path dir = fs::path(CRUMBLE_TEST_DATA) / ".." / ".." / "examples" / "sweep";
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".toml" || e.path().filename() == "reduced_base.toml") continue;
    ++files;
    SCOPED_TRACE(e.path().filename().string());
    const auto plan = crumble::load_sweep(e.path().string(), "");
    ASSERT_FALSE(plan.points.empty());
    // The grid's corners (smallest and largest chi and Delta; ranges are intervals).
    double c0 = 1e9, c1 = -1, d0 = 1e9, d1 = -1;
    for (const auto& pt : plan.points)
      c0 = std::min(c0, pt.chi), c1 = std::max(c1, pt.chi), d0 = std::min(d0, pt.delta), d1 = std::max(d1, pt.delta);
    for (const auto& pt : plan.points) {
      if ((pt.chi != c0 && pt.chi != c1) || (pt.delta != d0 && pt.delta != d1) || pt.seed != plan.points[0].seed) continue;
      auto ps = crumble::load_config(plan.base);
      for (const auto& s : plan.sets) crumble::apply_override(ps, s);
      crumble::apply_override(ps, fmt::format("contact.chi={}", pt.chi));
      crumble::apply_override(ps, fmt::format("sample.delta={}", pt.delta));
      crumble::apply_override(ps, fmt::format("sample.seed={}", pt.seed));
      EXPECT_NO_THROW(crumble::validate_case(ps)) << pt.name;
    }
  }
  EXPECT_GE(files, 8u);
}
