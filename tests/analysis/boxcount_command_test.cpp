#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "app/analysis_commands.hpp"

namespace crumble {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string carpet_csv(bool discs) {
  std::string s = discs ? "radius,x,y,group\n" : "x,y\n";
  const int n = 27;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      bool hole = false;
      for (int a = i, b = j; a > 0 || b > 0; a /= 3, b /= 3)
        if (a % 3 == 1 && b % 3 == 1) hole = true;
      if (hole) continue;
      const double x = (i + 0.5) / n, y = (j + 0.5) / n;
      s += discs ? std::to_string(0.5 / n) + "," + std::to_string(x) + "," + std::to_string(y) + ",0\n"
                 : std::to_string(x) + "," + std::to_string(y) + "\n";
    }
  return s;
}

TEST(AnalysisBoxcountCommand, GoodInputReturnsZero) {
  const auto pts = write_file("bc_points.csv", carpet_csv(false));
  EXPECT_EQ(boxcount_command(pts, "", false), 0);
  EXPECT_EQ(boxcount_command(pts, "0,1,0,1", true), 0);
  const auto discs = write_file("bc_discs.csv", carpet_csv(true));
  EXPECT_EQ(boxcount_command(discs, "0, 1, 0, 1", true), 0);
  // A horizontal line of points: the zero height of the bounding box is padded.
  EXPECT_EQ(boxcount_command(write_file("bc_line.csv", "x,y\n0,1\n0.25,1\n0.5,1\n0.75,1\n1,1\n\n"), "", false), 0);
}

TEST(AnalysisBoxcountCommand, BadInputReturnsTwo) {
  const auto pts = write_file("bc_points2.csv", carpet_csv(false));
  EXPECT_EQ(boxcount_command(write_file("bc_missing_dir_does_not_exist.csv", "") + ".nope", "", false), 2);
  EXPECT_EQ(boxcount_command(write_file("bc_empty.csv", ""), "", false), 2);
  EXPECT_EQ(boxcount_command(write_file("bc_header.csv", "a,b\n1,2\n"), "", false), 2);
  EXPECT_EQ(boxcount_command(write_file("bc_noheaderonly.csv", "x,y\n"), "", false), 2);
  EXPECT_EQ(boxcount_command(write_file("bc_nan.csv", "x,y\n0,0\n1,zz\n"), "", false), 2);
  EXPECT_EQ(boxcount_command(write_file("bc_fields.csv", "x,y\n0,0\n1\n"), "", false), 2);
  EXPECT_EQ(boxcount_command(write_file("bc_radius.csv", "x,y,radius\n0,0,0.1\n1,1,-0.1\n"), "", false), 2);
  EXPECT_EQ(boxcount_command(write_file("bc_same.csv", "x,y\n0.5,0.5\n0.5,0.5\n"), "", false), 2);
  EXPECT_EQ(boxcount_command(pts, "0,1,0", false), 2);
  EXPECT_EQ(boxcount_command(pts, "0,1,1,0", false), 2);
  EXPECT_EQ(boxcount_command(pts, "0,1,0,abc", false), 2);
  EXPECT_EQ(boxcount_command(pts, "0,0.5,0,1", false), 2);  // points beyond x1
  EXPECT_EQ(boxcount_command(pts, "0,0.5,0,1", true), 0);   // ... wrap when periodic
}

}  // namespace
}  // namespace crumble
