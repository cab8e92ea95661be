// The command line: the example case runs and writes its trajectory; bad input gives
// a clear error naming the key or line, and exit code 2.
#include <gtest/gtest.h>

#include "support/shell.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {
using crumble::test::Cmd;
Cmd sh(const std::string& args) { return crumble::test::crumble_cli(args); }

fs::path scratch(const std::string& name) { return crumble::test::scratch_dir("crumble_cli", name); }

const char* pair_case = R"(
[particles]
file = "pair.csv"
[box]
x = [-1.0e-3, 1.0e-3]
y = [-1.0e-3, 1.0e-3]
y_walls = false
[material]
E = 4.9e9
nu = 0.23
rho = 2.48e3
mu = 0.5
[contact]
chi = 0.0
eta_n = 0.0
eta_s = 0.0
[time]
dt = "auto"
[[stage]]
type = "free"
duration = 1.0e-5
[output]
trajectory_every = 1
)";

void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

fs::path make_case(const std::string& name, const std::string& toml, const std::string& csv) {
  const auto d = scratch(name);
  write(d / "case.toml", toml);
  write(d / "pair.csv", csv);
  return d;
}

const std::string good_csv = "x,y,radius,vx,vy,omega\n-1.2e-4,0,1e-4,0.5,0,0\n0.9e-4,0,0.7e-4,-0.5,0,0\n";

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const auto k = s.find(a);
  EXPECT_NE(k, std::string::npos) << a;
  return s.replace(k, a.size(), b);
}
}  // namespace

TEST(Cli, ExampleCaseRunsAndWritesTrajectory) {
  const auto d = make_case("good", pair_case, good_csv);
  const auto r = sh("run " + (d / "case.toml").string() + " --out " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream t(d / "out" / "trajectory.csv");
  std::string header, line;
  std::getline(t, header);
  EXPECT_EQ(header, "step,time,id,x,y,vx,vy,omega");
  std::size_t rows = 0;
  while (std::getline(t, line)) ++rows;
  EXPECT_GT(rows, 200u);
  EXPECT_EQ(rows % 2, 0u);  // two powders per output step
  EXPECT_TRUE(fs::exists(d / "out" / "config.toml"));
  // An existing run directory is not overwritten without --force.
  const auto again = sh("run " + (d / "case.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.out.find("--force"), std::string::npos) << again.out;
  EXPECT_EQ(sh("run " + (d / "case.toml").string() + " --out " + (d / "out").string() + " --force").code, 0);
}

TEST(Cli, MissingParticleFile) {
  const auto d = make_case("missing", replace(pair_case, "pair.csv", "nothere.csv"), good_csv);
  const auto r = sh("run " + (d / "case.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("nothere.csv"), std::string::npos) << r.out;
}

TEST(Cli, MalformedParticleFileNamesTheLine) {
  const auto d = make_case("malformed", pair_case, "x,y,radius,vx,vy,omega\n0,0,1e-4,0,0,0\n1e-3,0,abc,0,0,0\n");
  const auto r = sh("run " + (d / "case.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("pair.csv:3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("radius"), std::string::npos) << r.out;
  const auto d2 = make_case("noheader", pair_case, "x,y,vx,vy,omega\n0,0,0,0,0\n");
  const auto r2 = sh("run " + (d2 / "case.toml").string() + " --out " + (d2 / "out").string());
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.out.find("'radius'"), std::string::npos) << r2.out;
}

TEST(Cli, UnknownKeySuggestsNearest) {
  const auto d = make_case("unknown", replace(pair_case, "eta_s = 0.0", "eta_z = 0.0"), good_csv);
  const auto r = sh("run " + (d / "case.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("contact.eta_z"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("contact.eta_s"), std::string::npos) << r.out;  // the suggestion
  EXPECT_NE(r.out.find("case.toml:16"), std::string::npos) << r.out;   // file and line
}

TEST(Cli, OutOfRangeAndWrongType) {
  const auto d = make_case("range", replace(pair_case, "nu = 0.23", "nu = 0.7"), good_csv);
  const auto r = sh("run " + (d / "case.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("material.nu"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.5]"), std::string::npos) << r.out;  // the allowed range
  const auto d2 = make_case("type", replace(pair_case, "dt = \"auto\"", "dt = \"fast\""), good_csv);
  const auto r2 = sh("run " + (d2 / "case.toml").string() + " --out " + (d2 / "out").string());
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.out.find("time.dt"), std::string::npos) << r2.out;
  // --set goes through the same validation.
  const auto d3 = make_case("set", pair_case, good_csv);
  const auto r3 = sh("run " + (d3 / "case.toml").string() + " --out " + (d3 / "out").string() + " --set contact.chi=-1");
  EXPECT_EQ(r3.code, 2);
  EXPECT_NE(r3.out.find("contact.chi"), std::string::npos) << r3.out;
  // A TOML syntax error names the line.
  const auto d4 = make_case("syntax", replace(pair_case, "mu = 0.5", "mu = = 0.5"), good_csv);
  const auto r4 = sh("run " + (d4 / "case.toml").string() + " --out " + (d4 / "out").string());
  EXPECT_EQ(r4.code, 2);
  EXPECT_NE(r4.out.find("case.toml:12"), std::string::npos) << r4.out;
}

TEST(Cli, BenchPrintsJson) {
  const auto r = sh("bench --steps 20 --warmup 0 --per-row 20 --rows 20 --json --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"particle_steps_per_second\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"contacts\": 1200"), std::string::npos) << r.out;  // 400 powders x 6 / 2
  EXPECT_NE(r.out.find("\"system\": \"lattice\""), std::string::npos) << r.out;
  const auto p = sh("bench --system packing --steps 20 --warmup 10 --per-row 20 --rows 21 --json --threads 1");
  ASSERT_EQ(p.code, 0) << p.out;  // odd rows are fine: the packing is not periodic in y
  EXPECT_NE(p.out.find("\"system\": \"packing\", \"particles\": 420,"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("\"chi\": 1,"), std::string::npos) << p.out;  // the paper's chi = 1 by default
  const auto bad = sh("bench --system crystal");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("crystal"), std::string::npos) << bad.out;
}
