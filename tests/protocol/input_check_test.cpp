// Inputs that cannot be right are refused before any work, with the file and line named:
// powders at the same place or overlapping beyond the blow-up limit, outside a closed
// box or cut into its wall, more powder than the box holds, a grid jitter larger than
// the gap, a hexagonal grid whose jitter makes neighbours overlap. Acceptable inputs
// still run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/shell.hpp"

namespace fs = std::filesystem;

namespace {
const char* file_case = R"(
[particles]
file = "p.csv"
[box]
x = [-1.0e-3, 1.0e-3]
y = [-1.0e-3, 1.0e-3]
y_walls = true
[[stage]]
type = "free"
duration = 1.0e-7
)";

const char* grid_case = R"([sample]
nx = 20
ny = 20
lattice = "hex"
spacing = 1.02
jitter = 0.0095
[[stage]]
type = "compress"
settle = "none"  # the settle has tests of its own (compress_test.cpp); here it would double the stage
max_time = 1.0e-6
)";

struct Dir {
  fs::path d;
  explicit Dir(const std::string& name) : d(fs::temp_directory_path() / ("crumble_input_" + name)) {
    fs::remove_all(d);
    fs::create_directories(d);
  }
};

crumble::test::Cmd run_file_case(const Dir& t, const std::string& csv, const std::string& extra = "") {
  std::ofstream(t.d / "case.toml") << file_case;
  std::ofstream(t.d / "p.csv") << csv;
  return crumble::test::crumble_cli("run " + (t.d / "case.toml").string() + " --out " + (t.d / "out").string() + " " +
                                    extra);
}

void expect_refused(const Dir& t, const crumble::test::Cmd& r, const std::vector<std::string>& needles) {
  EXPECT_EQ(r.code, 2) << r.out;
  for (const auto& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << "expected '" << n << "' in " << r.out;
  EXPECT_FALSE(fs::exists(t.d / "out")) << "work started";
}
}  // namespace

TEST(InputCheck, TwoPowdersAtTheSamePlace) {
  Dir t("same");
  const std::string csv = "x,y,radius,vx,vy,omega\n0,0,1e-4,0,0,0\n\n3e-4,0,1e-4,0,0,0\n3e-4,0,1e-4,0,0,0\n";
  const auto p = (t.d / "p.csv").string();
  expect_refused(t, run_file_case(t, csv),
                 {p + ":4: powder at (0.0003, 0) m overlaps the powder of " + p + ":5", "1 of a_i + a_j (the same place)",
                  "output.max_overlap = 0.2", "blow-up"});
}

TEST(InputCheck, OverlapAboveTheLimitRefusedBelowAccepted) {
  Dir t("overlap");
  // Overlap 0.25 of a_i + a_j: refused at the default limit 0.2, accepted with 0.3.
  const std::string csv = "x,y,radius,vx,vy,omega\n0,0,1e-4,0,0,0\n1.5e-4,0,1e-4,0,0,0\n";
  expect_refused(t, run_file_case(t, csv), {"p.csv:2", "p.csv:3", "0.25 of a_i + a_j"});
  const auto ok = run_file_case(t, csv, "--set output.max_overlap=0.3");
  EXPECT_EQ(ok.code, 0) << ok.out;
  // Periodic images count: powders at both x ends of the box touch through the boundary.
  Dir u("image");
  expect_refused(u, run_file_case(u, "x,y,radius,vx,vy,omega\n-0.99e-3,0,1e-4,0,0,0\n0.95e-3,0,1e-4,0,0,0\n"),
                 {"p.csv:2", "p.csv:3", "0.7 of a_i + a_j"});
}

TEST(InputCheck, OutsideTheClosedBoxOrIntoItsWall) {
  Dir t("outside");
  expect_refused(t, run_file_case(t, "x,y,radius,vx,vy,omega\n0,0,1e-4,0,0,0\n0,1.2e-3,1e-4,0,0,0\n"),
                 {"p.csv:3: powder at y = 0.0012 m lies outside the box closed by walls at y = -0.001 and 0.001 m"});
  Dir u("wall");
  expect_refused(u, run_file_case(u, "x,y,radius,vx,vy,omega\n0,-0.95e-3,1e-4,0,0,0\n"),
                 {"p.csv:2: powder at y = -0.00095 m with radius 0.0001 m cuts 0.5 of its radius into the bottom wall"});
  // Periodic in y: the same powder is fine.
  std::string c = file_case;
  c.replace(c.find("y_walls = true"), 14, "y_walls = false");
  std::ofstream(u.d / "case.toml") << c;
  EXPECT_EQ(crumble::test::crumble_cli("run " + (u.d / "case.toml").string() + " --out " + (u.d / "out").string()).code, 0);
}

TEST(InputCheck, MorePowderThanTheBoxHolds) {
  Dir t("fit");
  std::string csv = "x,y,radius,vx,vy,omega\n";
  for (int k = 0; k < 40; ++k) csv += std::to_string(-0.9e-3 + k * 4.5e-5) + ",0,2e-4,0,0,0\n";
  expect_refused(t, run_file_case(t, csv), {"the 40 powders cannot fit the box", "times the box's"});
}

TEST(InputCheck, GridJitterBeyondTheGapAndHexOverlaps) {
  Dir t("grid");
  std::string c = grid_case;
  std::ofstream(t.d / "case.toml") << std::string(c).replace(c.find("jitter = 0.0095"), 15, "jitter = 0.2");
  auto r = crumble::test::crumble_cli("run " + (t.d / "case.toml").string() + " --out " + (t.d / "out").string());
  expect_refused(t, r, {(t.d / "case.toml").string() + ":6: sample.jitter = 0.2 is more than the gap", "0.00717"});
  // Within the square grid's bound 0.5 (1 - 1/1.02) = 0.0098, but the hexagonal grid's
  // diagonal neighbours can meet above 0.366 (1 - 1/1.02) = 0.00717: refused up front,
  // whatever the seed (it had been left to the placement check, which some seeds pass).
  std::ofstream(t.d / "case.toml") << c;
  r = crumble::test::crumble_cli("run " + (t.d / "case.toml").string() + " --out " + (t.d / "out").string());
  expect_refused(t, r, {":6: sample.jitter = 0.0095 is more than the gap", "hexagonal grid", "1/(1 + sqrt 3)",
                        "= 0.00717 of the pitch"});
  // The square grid: refused above 0.5 (1 - 1/1.02) = 0.0098, fine below (axis neighbours only).
  std::string sq = std::string(c).replace(c.find("\"hex\""), 5, "\"square\"");
  std::ofstream(t.d / "case.toml") << std::string(sq).replace(sq.find("jitter = 0.0095"), 15, "jitter = 0.0100");
  r = crumble::test::crumble_cli("run " + (t.d / "case.toml").string() + " --out " + (t.d / "out").string());
  expect_refused(t, r, {"sample.jitter = 0.01 is more than the gap", "on the square grid", "0.5 (1 - 1/spacing) = 0.009794"});
  std::ofstream(t.d / "case.toml") << std::string(c).replace(c.find("\"hex\""), 5, "\"square\"");
  r = crumble::test::crumble_cli("run " + (t.d / "case.toml").string() + " --out " + (t.d / "out").string());
  EXPECT_EQ(r.code, 0) << r.out;
}
