// widen_csv_header: a progress file written by an older build (fewer columns) gets the
// new header and empty fields, so rows appended after it line up; anything else is refused.
#include "io/csv_header.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "support/shell.hpp"

namespace fs = std::filesystem;
using crumble::widen_csv_header;
using crumble::test::slurp;

namespace {
void put(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
}  // namespace

TEST(CsvHeader, AnOlderHeaderGetsTheNewColumnsAsEmptyFields) {
  const auto p = crumble::test::scratch_dir("crumble_csv", "widen") / "a.csv";
  put(p, "step,x\n1,0.5\n2,0.25\n");
  widen_csv_header(p.string(), "step,x,bottom,top");
  EXPECT_EQ(slurp(p), "step,x,bottom,top\n1,0.5,,\n2,0.25,,\n");
  widen_csv_header(p.string(), "step,x,bottom,top");  // already the header: unchanged
  EXPECT_EQ(slurp(p), "step,x,bottom,top\n1,0.5,,\n2,0.25,,\n");
}

TEST(CsvHeader, AMissingFileIsLeftAlone) {
  const auto p = crumble::test::scratch_dir("crumble_csv", "missing") / "none.csv";
  widen_csv_header(p.string(), "step,x");
  EXPECT_FALSE(fs::exists(p));
}

TEST(CsvHeader, AHeaderThatIsNotAPrefixIsRefusedNamingTheFile) {
  const auto p = crumble::test::scratch_dir("crumble_csv", "other") / "b.csv";
  put(p, "step,y\n1,2\n");
  try {
    widen_csv_header(p.string(), "step,x,y");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("b.csv"), std::string::npos) << e.what();
  }
  // "step,x" is a prefix of "step,xy" as text, not as columns: refused too.
  put(p, "step,x\n1,2\n");
  EXPECT_THROW(widen_csv_header(p.string(), "step,xy"), std::runtime_error);
  EXPECT_EQ(slurp(p), "step,x\n1,2\n");
}
