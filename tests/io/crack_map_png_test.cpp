#include "io/crack_map_png.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace crumble {
namespace {

// Mean of R, G, B at pixel (px, py) of an image surface (0 black .. 255 white).
double grey_at(cairo_surface_t* s, double px, double py) {
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int i = static_cast<int>(std::floor(px)), j = static_cast<int>(std::floor(py));
  std::uint32_t v;
  std::memcpy(&v, data + j * stride + 4 * i, 4);
  return (((v >> 16) & 255) + ((v >> 8) & 255) + (v & 255)) / 3.0;
}

TEST(CrackMapPng, WritesPngWithDarkCracksAndLightPowders) {
  // 20 x 10 square grid of discs, radius 0.5, in [0, 20] x [0, 10]; crack along row 4,
  // and the disc at the right edge of row 7 (crossing x = 20 through the wrap).
  std::vector<double> x, y, r;
  std::vector<std::uint8_t> crack;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 20; ++i) {
      x.push_back(i + 0.5), y.push_back(j + 0.5), r.push_back(0.5);
      crack.push_back(j == 4 ? 1 : 0);
    }
  x.push_back(19.9), y.push_back(7.5), r.push_back(0.45), crack.push_back(1);
  const Domain d{0, 20, 0, 10};
  CrackMapOptions o;
  o.width_px = 400;
  o.title = "Delta = 0.0, chi = 1.0";
  const auto path = (std::filesystem::path(::testing::TempDir()) / "crack_map_test.png").string();
  write_crack_map_png(path, x, y, r, crack, d, o);

  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::memcmp(sig, "\x89PNG\r\n\x1a\n", 8), 0);

  const CrackMapGeometry g = crack_map_geometry(d, o);
  EXPECT_DOUBLE_EQ(g.scale, 20.0);
  EXPECT_GT(g.top_px, 0);
  EXPECT_EQ(g.height_px, g.top_px + 200);
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), 400);
  EXPECT_EQ(cairo_image_surface_get_height(s), g.height_px);
  // Crack powder centres black, intact ones pale grey.
  EXPECT_LT(grey_at(s, g.px(5.5), g.py(4.5)), 40.0);
  EXPECT_LT(grey_at(s, g.px(12.5), g.py(4.5)), 40.0);
  EXPECT_GT(grey_at(s, g.px(5.5), g.py(2.5)), 180.0);
  EXPECT_LT(grey_at(s, g.px(5.5), g.py(2.5)), 240.0);  // grey, not background
  // The edge crack powder shows on the left too (periodic in x): 0.35 of it pokes out at x = 0.
  EXPECT_LT(grey_at(s, g.px(0.1), g.py(7.5)), 40.0);
  cairo_surface_destroy(s);
}

TEST(CrackMapPng, BadInputThrows) {
  const std::vector<double> x{1}, y{1}, r{0.5};
  const std::vector<std::uint8_t> c{1, 0};
  const Domain d{0, 2, 0, 2};
  const auto path = (std::filesystem::path(::testing::TempDir()) / "crack_map_bad.png").string();
  EXPECT_THROW(write_crack_map_png(path, x, y, r, c, d), std::invalid_argument);
  CrackMapOptions o;
  o.width_px = 4;
  EXPECT_THROW(crack_map_geometry(d, o), std::invalid_argument);
  EXPECT_THROW(write_crack_map_png("/nonexistent_dir_xyz/map.png", x, y, r, std::vector<std::uint8_t>{1}, d),
               std::runtime_error);
}

}  // namespace
}  // namespace crumble
