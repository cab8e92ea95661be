// A sweep stopped by SIGTERM passes the signal to its runs, which stop cleanly with a
// checkpoint; no new run starts; the same sweep command later finishes only what is
// missing, and the table equals that of an uninterrupted sweep. Locally and under mpirun.
// The runs last over a second (fracture run on to strain 0.8, whatever the fracture end's
// default; 2.8 s on the Intel Xeon VM of 2026-12-18), so the signal finds them running.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "support/shell.hpp"

extern char** environ;

namespace fs = std::filesystem;
using crumble::test::slurp;

namespace {
const char* base_case = R"(
[sample]
nx = 10
ny = 10
delta = 1.0
[contact]
chi = 2.0
branch = "unloading"
[[stage]]
type = "compress"
settle = "none"  # the settle has tests of its own (compress_test.cpp); here it would double the stage
max_time = 0.001
[[stage]]
type = "relax"
cycles = 0.5
gamma0 = 0.01
[[stage]]
type = "fracture"
max_strain = 0.8
end = "strain"
[output]
timeseries_every = 1000
checkpoint_every = 0
)";

fs::path setup(const std::string& name) {
  const fs::path d = crumble::test::scratch_dir("crumble_sweepstop", name);
  std::ofstream(d / "base.toml") << base_case;
  std::ofstream(d / "sweep.toml") << "base = \"base.toml\"\nchi = [1.0, 2.0]\ndelta = [0.0, 1.0]\nseeds = [5]\n"
                                     "threads_per_run = 1\nparallel = 2\n";
  return d;
}

// sweep.csv without its wall_seconds column.
std::string table(const fs::path& p) {
  std::ifstream in(p);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& console) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, console.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawnp(&pid, args[0].c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// Sends SIGTERM `delay` after a run has started its compression; returns the wait status.
int stop_when_running(pid_t pid, const fs::path& out,
                      std::chrono::milliseconds delay = std::chrono::milliseconds(100)) {
  const auto t0 = std::chrono::steady_clock::now();
  for (bool running = false; !running && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60);) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (fs::exists(out))
      for (const auto& e : fs::directory_iterator(out))
        if (e.is_directory() && slurp(e.path() / "timeseries.csv").find(",compress,") != std::string::npos) running = true;
  }
  std::this_thread::sleep_for(delay);
  EXPECT_EQ(::kill(pid, SIGTERM), 0);
  int st = 0;
  EXPECT_EQ(waitpid(pid, &st, 0), pid);
  return st;
}

// Every run directory: finished, or stopped cleanly with a checkpoint (waits for runs
// that outlive their rank under mpirun). Returns how many were stopped.
int check_runs_after_stop(const fs::path& out) {
  int stopped = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    if (!e.is_directory()) continue;
    const auto t0 = std::chrono::steady_clock::now();
    auto settled = [&] {
      return fs::exists(e.path() / "summary.json") ||
             slurp(e.path() / "log.txt").find("interrupted at step") != std::string::npos;
    };
    while (!settled() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_TRUE(settled()) << e.path() << ": neither finished nor stopped cleanly:\n" << slurp(e.path() / "log.txt");
    if (!fs::exists(e.path() / "summary.json")) {
      ++stopped;
      EXPECT_TRUE(fs::exists(e.path() / "checkpoint.bin")) << e.path();
    }
  }
  return stopped;
}
// Every run's console in a sweep directory (what a failed run said).
std::string consoles(const fs::path& out) {
  std::string all;
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().string().ends_with(".console.txt")) all += "--- " + e.path().filename().string() + "\n" + slurp(e.path());
  return all;
}
// The table of the uninterrupted sweep (computed once).
const std::string& reference_table() {
  static const std::string t = [] {
    const auto d = setup("reference");
    const auto r = crumble::test::crumble_cli("sweep " + (d / "sweep.toml").string() + " --out " + (d / "ref").string() +
                                              " --no-figures");
    EXPECT_EQ(r.code, 0) << r.out;
    return table(d / "ref" / "sweep.csv");
  }();
  return t;
}
}  // namespace

TEST(SweepStop, SigtermStopsTheRunsAndTheSameCommandFinishesTheRest) {
  const auto d = setup("local");
  const std::string exe = CRUMBLE_BINARY;
  const auto sweep = (d / "sweep.toml").string();
  const auto& ref = reference_table();
  ASSERT_NE(ref.find("chi2_delta1_seed5,done"), std::string::npos) << ref;
  const int st = stop_when_running(spawn({exe, "sweep", sweep, "--out", (d / "cut").string(), "--no-figures"},
                                         d / "console.txt"),
                                   d / "cut");
  const auto console = slurp(d / "console.txt");
  ASSERT_TRUE(WIFEXITED(st)) << console;
  EXPECT_EQ(WEXITSTATUS(st), 143) << console;
  EXPECT_NE(console.find("stopped by SIGTERM (checkpoint kept"), std::string::npos) << console;
  EXPECT_NE(console.find("run the same sweep command again to finish only what is missing"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "cut" / "sweep.csv"));
  EXPECT_GE(check_runs_after_stop(d / "cut"), 1);
  const auto again = crumble::test::crumble_cli("sweep " + sweep + " --out " + (d / "cut").string() + " --no-figures");
  ASSERT_EQ(again.code, 0) << again.out << consoles(d / "cut");
  EXPECT_EQ(table(d / "cut" / "sweep.csv"), ref);
}

TEST(SweepStop, UnderMpirunToo) {
  const auto d = setup("mpi");
  const std::string exe = CRUMBLE_BINARY;
  const auto sweep = (d / "sweep.toml").string();
  // mpirun forwards the signal with a delay that, on a loaded machine, can outlast a
  // sub-second run: an attempt in which every started run finished first shows nothing
  // about the stop and is repeated in a fresh directory (at most three times).
  fs::path cut;
  int stopped = 0;
  std::string console;
  for (int attempt = 1; attempt <= 3 && stopped == 0; ++attempt) {
    cut = d / ("cut" + std::to_string(attempt));
    auto mpirun = crumble::test::mpirun_args();
    mpirun.insert(mpirun.end(), {exe, "sweep", sweep, "--out", cut.string(), "--no-figures"});
    const int st = stop_when_running(spawn(mpirun, d / "console.txt"), cut, std::chrono::milliseconds(0));
    console = slurp(d / "console.txt");
    stopped = check_runs_after_stop(cut);
    if (stopped == 0) continue;  // the signal came too late to show anything: try again
    EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) != 0) << console;  // mpirun reports the stop as a failure
    EXPECT_NE(console.find("interrupted by SIGTERM"), std::string::npos) << console;
  }
  EXPECT_GE(stopped, 1) << "in three attempts the signal never reached a running run:\n" << console;
  const auto again = crumble::test::shell(crumble::test::mpirun_command() + exe + " sweep " + sweep +
                                          " --out " + cut.string() + " --no-figures");
  ASSERT_EQ(again.code, 0) << again.out << consoles(cut);
  EXPECT_EQ(table(cut / "sweep.csv"), reference_table());
}
