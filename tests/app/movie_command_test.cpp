// crumble movie: frame count, the MP4's duration and frame count (ffprobe), and the
// pixels where known powders are, coloured by speed, group and broken contacts.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "io/frame_png.hpp"
#include "io/snapshot_reader.hpp"
#include "support/shell.hpp"

namespace fs = std::filesystem;
using namespace crumble;
using crumble::test::shell;

namespace {
fs::path scratch(const std::string& name) { return crumble::test::scratch_dir("crumble_movie", name); }

// Three powders in a periodic 2 x 1 mm box: A moves at 1 m/s in +x, B (fixed group)
// and C (rigid group) rest. 1000 steps of 1 us, a snapshot every 20 us: 50 frames.
// Each test gets its own directory: ctest runs the tests of this file in parallel.
fs::path three_powder_run(const std::string& name) {
  const fs::path d = scratch("three_" + name);
  std::ofstream(d / "three.csv") << "x,y,radius,vx,vy,omega,group\n"
                                    "3.0e-4,5.0e-4,1.0e-4,1.0,0.0,0.0,0\n"
                                    "1.5e-3,2.5e-4,1.0e-4,0.0,0.0,0.0,1\n"
                                    "1.5e-3,7.5e-4,1.0e-4,0.0,0.0,0.0,2\n";
  std::ofstream(d / "three.toml") << "[particles]\nfile = \"three.csv\"\n[box]\nx = [0.0, 2.0e-3]\ny = [0.0, 1.0e-3]\n"
                                     "y_walls = false\n[time]\ndt = 1.0e-6\n[[stage]]\ntype = \"free\"\n"
                                     "duration = 1.0e-3\n[output]\nsnapshot_interval = 2.0e-5\n";
  const auto r = crumble::test::crumble_cli("run " + (d / "three.toml").string() + " --out " + (d / "run").string() +
                                            " --threads 1");
  EXPECT_EQ(r.code, 0) << r.out;
  return d / "run";
}

struct Png {
  explicit Png(const fs::path& p) : s(cairo_image_surface_create_from_png(p.c_str())) {}
  ~Png() { cairo_surface_destroy(s); }
  bool ok() const { return cairo_surface_status(s) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(s); }
  int height() const { return cairo_image_surface_get_height(s); }
  Rgb at(double px, double py) const {
    std::uint32_t v;
    std::memcpy(&v, cairo_image_surface_get_data(s) + static_cast<int>(py) * cairo_image_surface_get_stride(s) +
                        4 * static_cast<int>(px), 4);
    return v & 0xffffff;
  }
  cairo_surface_t* s;
};

// Geometry of a 400 px frame of the three-powder box: 2e5 px/m, 16 px title band, y
// from the lowest to the highest powder edge (1.5e-4 .. 8.5e-4 m: 140 px).
double px(double x) { return x * 2e5; }
double py(double y) { return 16 + (8.5e-4 - y) * 2e5; }

bool have(const char* tool) { return shell(std::string("command -v ") + tool + " >/dev/null").code == 0; }
}  // namespace

TEST(MovieCommand, FramesDurationAndPixelsBySpeed) {
  if (!have("ffmpeg") || !have("ffprobe")) GTEST_SKIP() << "SKIPPED LOUDLY: ffmpeg/ffprobe not installed (apt-get install ffmpeg)";
  const fs::path run = three_powder_run("t1");
  const auto r = crumble::test::crumble_cli("movie " + run.string() + " --colour speed --speed-max 1 --width 400");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("[movie]"), std::string::npos) << r.out;  // the progress bar
  // 50 periodic snapshots; the stage-end one at step 1000 replaces the periodic one there.
  std::size_t frames = 0;
  for (const auto& f : fs::directory_iterator(run / "movie")) frames += f.path().extension() == ".png";
  EXPECT_EQ(frames, 50u);
  const auto probe = shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                           "stream=nb_read_frames,width,height:format=duration -of default=nw=1 " +
                           (run / "movie.mp4").string());
  ASSERT_EQ(probe.code, 0) << probe.out;
  EXPECT_NE(probe.out.find("nb_read_frames=50\n"), std::string::npos) << probe.out;
  EXPECT_NE(probe.out.find("width=400\n"), std::string::npos) << probe.out;
  // The frame is 140 px of sample + 16 px of title (+1 from rounding up); the MP4 pads it to even.
  const int h = Png(run / "movie" / "frame_00000.png").height();
  EXPECT_GE(h, 156);
  EXPECT_LE(h, 157);
  EXPECT_NE(probe.out.find(fmt::format("height={}\n", h + h % 2)), std::string::npos) << probe.out;
  const auto d = probe.out.find("duration=");
  ASSERT_NE(d, std::string::npos) << probe.out;
  EXPECT_NEAR(std::stod(probe.out.substr(d + 9)), 50 / 25.0, 1e-3);  // 50 frames at 25 fps

  const Rgb fast = speed_colour(1.0, 1.0), rest = speed_colour(0.0, 1.0);
  EXPECT_EQ(fast, 0xd90d0du);
  EXPECT_EQ(rest, 0x0d0d59u);
  for (int k : {0, 24, 49}) {
    const Png png(run / "movie" / fmt::format("frame_{:05d}.png", k));
    ASSERT_TRUE(png.ok());
    EXPECT_EQ(png.width(), 400);
    EXPECT_EQ(png.height(), h);
    const double t = 20e-6 * (k + 1);
    EXPECT_EQ(png.at(px(3e-4 + t), py(5e-4)), fast) << "frame " << k;  // A where it has moved to
    EXPECT_EQ(png.at(px(1.5e-3), py(2.5e-4)), rest) << "frame " << k;  // B at rest
    EXPECT_EQ(png.at(px(1.0e-3), py(2.0e-4)), 0xffffffu) << "frame " << k;  // background
  }
  // A's start is empty by the last frame (it moved 1 mm).
  EXPECT_EQ(Png(run / "movie" / "frame_00049.png").at(px(3e-4), py(5e-4)), 0xffffffu);
}

TEST(MovieCommand, GroupColoursAndFramesOnly) {
  const fs::path run = three_powder_run("t2");
  const auto r = crumble::test::crumble_cli("movie " + run.string() + " --colour group --width 400 --frames-only");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(run / "movie.mp4"));
  const Png png(run / "movie" / "frame_00000.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.at(px(3.2e-4), py(5e-4)), group_colour(0));
  EXPECT_EQ(png.at(px(1.5e-3), py(2.5e-4)), group_colour(1));
  EXPECT_EQ(png.at(px(1.5e-3), py(7.5e-4)), group_colour(2));
  EXPECT_EQ(group_colour(0), 0xd1d1d1u);
  EXPECT_EQ(group_colour(1), 0x1a1a1au);
  EXPECT_EQ(group_colour(2), 0x808080u);
}

TEST(MovieCommand, BrokenContactsOfAFracturedSample) {
  // 12 x 12 powders sheared to strain 0.15: some powders lose contacts.
  const fs::path d = scratch("grid");
  std::ofstream(d / "g.toml") << "[sample]\nnx = 12\nny = 12\ndelta = 1.0\nseed = 3\n[contact]\nchi = 1.0\n"
                                 "branch = \"unloading\"\n[[stage]]\ntype = \"compress\"\ncheck_every = 500\n"
                                 "[[stage]]\ntype = \"relax\"\ncycles = 0.25\n[[stage]]\ntype = \"fracture\"\n"
                                 "max_strain = 0.15\n";
  const fs::path run = d / "run";
  ASSERT_EQ(crumble::test::crumble_cli("run " + (d / "g.toml").string() + " --out " + run.string() + " --threads 1").code, 0);
  const auto r = crumble::test::crumble_cli("movie " + run.string() + " --stage fracture --frames-only --width 600");
  ASSERT_EQ(r.code, 0) << r.out;
  // Only the end-of-fracture snapshot (no periodic ones): one frame, and the note on smoothness.
  EXPECT_TRUE(fs::exists(run / "movie" / "frame_00000.png"));
  EXPECT_FALSE(fs::exists(run / "movie" / "frame_00001.png"));
  EXPECT_NE(r.out.find("note: only 1 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--set output.snapshot_interval=1e-4"), std::string::npos) << r.out;
  const auto list = read_snapshot_list(run.string());
  const auto& end = list.back();
  ASSERT_EQ(end.tag, "end_fracture");
  // The frame's domain: the box in x, the powders' extent in y (of the one frame here).
  const DumpFrame f = read_lammps_dump((run / end.dump).string());
  const auto &x = f.column("x"), &y = f.column("y"), &b = f.column("broken"), &rad = f.column("radius");
  Domain dom{f.xlo, f.xhi, 1e300, -1e300};
  for (std::size_t i = 0; i < y.size(); ++i) dom.y0 = std::min(dom.y0, y[i] - rad[i]), dom.y1 = std::max(dom.y1, y[i] + rad[i]);
  EXPECT_LT(dom.y1, f.yhi - 1e-4);  // compressed well below the grid's box
  CrackMapOptions o;
  o.width_px = 600;
  o.title = "t";
  const CrackMapGeometry g = crack_map_geometry(dom, o);
  const Png png(run / "movie" / "frame_00000.png");
  ASSERT_TRUE(png.ok());
  int broken = 0, intact = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i] - dom.width() * std::floor((x[i] - dom.x0) / dom.width());
    EXPECT_EQ(png.at(g.px(xi), g.py(y[i])), broken_colour(b[i])) << "powder " << i << " broken " << b[i];
    (b[i] > 0 ? broken : intact)++;
  }
  EXPECT_GT(broken, 3);
  EXPECT_GT(intact, 50);
  EXPECT_EQ(broken_colour(0), 0xd1d1d1u);
  EXPECT_EQ(broken_colour(3), 0x000000u);
}

TEST(MovieCommand, ErrorsNameTheProblem) {
  const fs::path d = scratch("empty");
  auto r = crumble::test::crumble_cli("movie " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no snapshots.pvd"), std::string::npos) << r.out;
  r = crumble::test::crumble_cli("movie " + d.string() + " --colour rainbow");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("rainbow"), std::string::npos) << r.out;
}
