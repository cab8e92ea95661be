// Snapshot writers: the binary VTU's exact layout and size against ASCII for a
// 40,000-powder snapshot (times printed for docs), LAMMPS dump ids from 1, bad format names.
#include "io/snapshot.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>

#include <random>

#include "protocol/sample.hpp"
#include "support/shell.hpp"

namespace fs = std::filesystem;
using namespace crumble;

namespace {
Particles grid(int nx, int ny) {
  Particles p;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      p.add(2.2e-4 * i + 1e-6 * j, 2.2e-4 * j, 1e-4 * (1 + 0.01 * ((i * 7 + j) % 5)), 0.01 * i, -0.02 * j, 3.0 * i,
            static_cast<Group>(j == 0 ? 1 : j == ny - 1 ? 2 : 0), 2480.0, static_cast<std::int64_t>(p.size()));
  return p;
}

// The paper's 200 x 200 sample (Delta = 1%) with thermal-looking velocities and spins.
Particles paper_sample() {
  SampleSpec s;
  s.delta = 1.0;
  Particles p = make_sample(s).p;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.01);
  for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = g(rng), p.vy[i] = g(rng), p.omega[i] = 100 * g(rng);
  return p;
}

double seconds_to_write(const std::string& path, const Particles& p, const SnapshotFields& f, VtuFormat fmt) {
  const auto t0 = std::chrono::steady_clock::now();
  write_vtu(path, p, f, 1.25e-3, 4321, fmt);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

TEST(Snapshot, BinaryVtuOf40000PowdersIsExactAndSmallerThanAscii) {
  const Particles p = paper_sample();
  const std::size_t n = p.size();
  ASSERT_EQ(n, 40000u);
  SnapshotFields f;
  f.contacts.assign(n, 4);
  f.broken.assign(n, 0);
  f.broken[17] = 2;
  const auto dir = fs::path(::testing::TempDir());
  const std::string bin = (dir / "snap_bin.vtu").string(), asc = (dir / "snap_ascii.vtu").string();
  double tb = 1e9, ta = 1e9;  // best of 3
  for (int k = 0; k < 3; ++k) {
    tb = std::min(tb, seconds_to_write(bin, p, f, VtuFormat::Binary));
    ta = std::min(ta, seconds_to_write(asc, p, f, VtuFormat::Ascii));
  }
  const auto sb = fs::file_size(bin), sa = fs::file_size(asc);
  std::printf("VTU, %zu powders: binary %.2f MB in %.1f ms, ascii %.2f MB in %.1f ms (size x%.2f, time x%.1f)\n", n,
              sb / 1e6, 1e3 * tb, sa / 1e6, 1e3 * ta, double(sa) / double(sb), ta / tb);
  // Payload: position 24, connectivity 4, offsets 4, types 1, id 8, radius 8, velocity 24,
  // omega 8, group/contacts/broken 3 x 4 bytes per powder, and a UInt64 size per array.
  const std::size_t payload = n * (24 + 4 + 4 + 1 + 8 + 8 + 24 + 8 + 12) + 11 * 8;
  const std::string text = crumble::test::slurp(bin);
  const auto start = text.find("<AppendedData encoding=\"raw\">");
  ASSERT_NE(start, std::string::npos);
  const auto us = text.find('_', start);
  const auto end = text.rfind("\n  </AppendedData>");
  EXPECT_EQ(end - (us + 1), payload);
  EXPECT_LT(sb, sa);
  // First array (positions): its byte count, then x0, y0, 0 as little-endian doubles.
  std::uint64_t size;
  double xyz[3];
  std::memcpy(&size, text.data() + us + 1, 8);
  std::memcpy(xyz, text.data() + us + 9, 24);
  EXPECT_EQ(size, 24 * n);
  EXPECT_EQ(xyz[0], p.x[0]);
  EXPECT_EQ(xyz[1], p.y[0]);
  EXPECT_EQ(xyz[2], 0.0);
  EXPECT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
  const std::string a = crumble::test::slurp(asc);
  EXPECT_EQ(a.find("AppendedData"), std::string::npos);
  EXPECT_NE(a.find("Name=\"broken\" NumberOfComponents=\"1\" format=\"ascii\">"), std::string::npos);
}

TEST(Snapshot, LammpsDumpIdsStartAtOne) {
  const Particles p = grid(3, 2);
  const auto path = (fs::path(::testing::TempDir()) / "ids.dump").string();
  write_lammps_dump(path, p, Box{0, 1e-3, 0, 1e-3, false}, {}, 7);
  const std::string t = crumble::test::slurp(path);
  const auto atoms = t.find("ITEM: ATOMS id type x y z");
  ASSERT_NE(atoms, std::string::npos);
  const auto first = t.find('\n', atoms) + 1;
  EXPECT_EQ(t.substr(first, 4), "1 2 ");  // powder id 0, black layer (group 1) -> type 2
  EXPECT_NE(t.find("\n6 3 "), std::string::npos);  // powder id 5, gray layer -> type 3
  EXPECT_EQ(t.find("\n0 ", atoms), std::string::npos);
}

TEST(Snapshot, VtuFormatNames) {
  EXPECT_EQ(vtu_format_from("binary"), VtuFormat::Binary);
  EXPECT_EQ(vtu_format_from("ascii"), VtuFormat::Ascii);
  try {
    vtu_format_from("base64");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("output.vtu_format"), std::string::npos);
  }
}
