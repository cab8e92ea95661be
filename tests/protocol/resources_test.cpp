// The memory guard (issue 26): a run that cannot fit is refused before it allocates,
// and the estimate is measured against the peak resident memory of real runs.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "io/config.hpp"
#include "io/system_memory.hpp"
#include "protocol/resources.hpp"
#include "support/shell.hpp"

using namespace crumble;
using namespace crumble::test;
namespace fs = std::filesystem;

namespace {
// Under AddressSanitizer a process's resident memory is not the run's: the shadow memory,
// the redzones and the quarantine of freed blocks (256 MB by default) come on top.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif

struct Measured {
  int code = -1;
  std::string out;
  double peak_bytes = 0;  // ru_maxrss of the child
};

// `crumble ARGS` in a child of its own (wait4 gives its own peak, not the largest of
// all children), with `env` ("NAME=VALUE" or "") added to the environment.
Measured crumble_measured(const std::vector<std::string>& args, const fs::path& log, const std::string& env = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    if (!env.empty()) putenv(const_cast<char*>(env.c_str()));
    std::vector<char*> argv{const_cast<char*>(CRUMBLE_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(CRUMBLE_BINARY, argv.data());
    _exit(127);
  }
  Measured m;
  int st = 0;
  rusage ru{};
  wait4(pid, &st, 0, &ru);
  m.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  m.out = slurp(log);
  m.peak_bytes = 1024.0 * static_cast<double>(ru.ru_maxrss);  // kB on Linux
  return m;
}

// DIR/hexN.toml: N x N powders of a = 1e-4 m in a hexagonal crystal, neighbours
// overlapping by 0.1% of a diameter (the dense packing a compression leaves: 3 pairs per
// powder), a free stage of about 30 steps: its end writes a snapshot and a checkpoint.
fs::path dense_case(const fs::path& dir, int n) {
  const double a = 1e-4, s = 2 * a * 0.999, h = s * std::sqrt(3.0) / 2;
  const auto csv = dir / fmt::format("hex{}.csv", n);
  std::ofstream f(csv);
  f << "x,y,radius,vx,vy,omega\n";
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) f << fmt::format("{:.9g},{:.9g},{},0,0,0\n", (c + 0.5 * (r % 2)) * s, (r + 0.5) * h, a);
  const auto toml = dir / fmt::format("hex{}.toml", n);
  std::ofstream(toml) << fmt::format(
      "[particles]\nfile = \"{}\"\n[box]\nx = [0.0, {:.12g}]\ny = [-1e-4, {:.12g}]\n"
      "[[stage]]\ntype = \"free\"\nduration = 2.0e-6\n",
      csv.filename().string(), n * s, (n + 0.5) * h + a);
  return toml;
}
}  // namespace

TEST(Resources, ASampleThatCannotFitIsRefusedBeforeAllocating) {
  // The case: 10^10 powders, within the parameters' bounds; it was killed by the
  // kernel's out-of-memory killer (exit 137, nothing said).
  const auto dir = scratch_dir("resources", "huge");
  const auto m = crumble_measured({"run", std::string(CRUMBLE_SOURCE_DIR) + "/examples/quick.toml", "--out",
                                   (dir / "run").string(), "--set", "sample.nx=100000", "--set", "sample.ny=100000"},
                                  dir / "out.txt");
  EXPECT_EQ(m.code, 2) << m.out;
  EXPECT_NE(m.out.find("error: --set sample.nx: sample.nx = 100000, sample.ny = 100000: 10000000000 powders need "
                       "about "),
            std::string::npos)
      << m.out;
  EXPECT_NE(m.out.find(" TB of memory, but "), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("available ("), std::string::npos) << m.out;
  EXPECT_FALSE(fs::exists(dir / "run"));
  // Refused before the sample existed: 10^10 powders' radii alone would be 80 GB.
  if (!kAsan) {
    EXPECT_LT(m.peak_bytes, 40e6) << m.out;
  }
}

TEST(Resources, AFakedSmallMemoryRefusesAModestSampleAndLetsItRunWithEnough) {
  const auto dir = scratch_dir("resources", "faked");
  const auto toml = dense_case(dir, 100);
  ParamSet ps = load_config(toml.string());
  const double est = estimate_run(ps, 1).bytes;
  const auto small = crumble_measured({"run", toml.string(), "--out", (dir / "a").string(), "--threads", "1"},
                                      dir / "a.txt", fmt::format("CRUMBLE_MEMORY_AVAILABLE={:.0f}", 0.5 * est));
  EXPECT_EQ(small.code, 2) << small.out;
  EXPECT_NE(small.out.find("hex100.csv': 10000 powders need about " + format_bytes(est) + " of memory, but " +
                           format_bytes(0.5 * est) + " is available (CRUMBLE_MEMORY_AVAILABLE="),
            std::string::npos)
      << small.out;
  EXPECT_FALSE(fs::exists(dir / "a"));
  const auto enough = crumble_measured({"run", toml.string(), "--out", (dir / "b").string(), "--threads", "1"},
                                       dir / "b.txt", fmt::format("CRUMBLE_MEMORY_AVAILABLE={:.0f}", 1.2 * est));
  EXPECT_EQ(enough.code, 0) << enough.out;
  EXPECT_NE(slurp(dir / "b" / "log.txt").find("estimate: 10000 powders need about " + format_bytes(est)),
            std::string::npos);
}

TEST(Resources, TheEstimateIsWithin30PercentOfTheMeasuredPeak) {
  if (kAsan) GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine are not the run's memory";
  const auto dir = scratch_dir("resources", "peak");
  for (int n : {48, 100, 200}) {
    const auto toml = dense_case(dir, n);
    const double est = estimate_run(load_config(toml.string()), 2).bytes;
    const auto m =
        crumble_measured({"run", toml.string(), "--out", (dir / fmt::format("run{}", n)).string(), "--threads", "2"},
                         dir / fmt::format("out{}.txt", n));
    ASSERT_EQ(m.code, 0) << m.out;
    std::printf("%d x %d powders: estimate %.1f MB, measured peak %.1f MB (%+.1f%%)\n", n, n, est / 1e6,
                m.peak_bytes / 1e6, 100 * (est / m.peak_bytes - 1));
    EXPECT_NEAR(est, m.peak_bytes, 0.3 * m.peak_bytes) << n << " x " << n;
  }
}

TEST(Resources, PowdersAreCountedWithoutReadingTheFile) {
  const auto dir = scratch_dir("resources", "count");
  std::ofstream(dir / "p.csv")
      << "x,y,radius,vx,vy,omega\n0,0,1e-4,0,0,0\n\n3e-4,0,1e-4,0,0,0\r\n  \n6e-4,0,1e-4,0,0,0";
  std::ofstream(dir / "c.toml") << "[particles]\nfile = \"p.csv\"\n[box]\nx = [-1e-3, 1e-3]\ny = [-1e-3, 1e-3]\n"
                                   "[[stage]]\ntype = \"free\"\nduration = 1e-6\n";
  EXPECT_EQ(planned_powders(load_config((dir / "c.toml").string())), 3u);
  ParamSet grid = load_config(std::string(CRUMBLE_SOURCE_DIR) + "/examples/paper.toml");
  EXPECT_EQ(planned_powders(grid), 40000u);
}

TEST(Resources, TheEnvironmentReplacesTheSystemsAvailableMemory) {
  setenv("CRUMBLE_MEMORY_AVAILABLE", "1.5G", 1);
  const auto a = available_memory();
  unsetenv("CRUMBLE_MEMORY_AVAILABLE");
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->bytes, 1.5e9);
  EXPECT_EQ(a->source, "CRUMBLE_MEMORY_AVAILABLE=1.5G");
  // From /proc/meminfo (or the cgroup): more than nothing, less than a petabyte.
  const auto sys = available_memory();
  ASSERT_TRUE(sys.has_value());
  EXPECT_GT(sys->bytes, 1e6);
  EXPECT_LT(sys->bytes, 1e15);
}
