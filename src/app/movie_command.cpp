// crumble movie RUNDIR: the run's snapshots as PNG frames (cairo) and an MP4 (ffmpeg).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "io/config.hpp"
#include "io/frame_png.hpp"
#include "io/progress.hpp"
#include "io/snapshot_reader.hpp"

namespace crumble {

namespace fs = std::filesystem;

namespace {
std::string quoted(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// Speed scale: the gray layer's speed in the run's fracture (or relax) stage.
double run_speed_scale(const std::string& dir) {
  const auto cfg = fs::path(dir) / "config.toml";
  if (!fs::exists(cfg)) return 0;
  const ParamSet ps = load_config(cfg.string());
  for (const char* type : {"fracture", "relax"})
    for (const auto& st : ps.stages)
      if (st.type == type) return st.real("velocity");
  return 0;
}
// The run's output.snapshot_interval [s] (0: unset or unknown).
double run_snapshot_interval(const std::string& dir) {
  const auto cfg = fs::path(dir) / "config.toml";
  return fs::exists(cfg) ? load_config(cfg.string()).real("output.snapshot_interval") : 0.0;
}
}  // namespace

int movie_command(const MovieOptions& o) {
  std::vector<SnapshotEntry> frames;
  try {
    if (o.colour != "broken" && o.colour != "speed" && o.colour != "group")
      throw ConfigError(fmt::format("--colour {}: use broken, speed or group", o.colour));
    for (const auto& e : read_snapshot_list(o.run_dir))
      if (o.stage.empty() || e.tag == o.stage || e.tag == "end_" + o.stage) {
        // A stage-end snapshot at the step of a periodic one replaces it (same state).
        if (!frames.empty() && frames.back().time == e.time) frames.back() = e;
        else frames.push_back(e);
      }
    if (frames.empty())
      throw ConfigError(fmt::format("{}: no snapshots{}", o.run_dir, o.stage.empty() ? "" : " of stage " + o.stage));
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  try {
    const fs::path dir(o.run_dir);
    // One frame for the whole movie: the box in x, the powders' extent over all frames
    // in y (the box's y range still holds the uncompressed grid).
    Domain d{0, 0, 1e300, -1e300};
    double vmax = o.speed_max > 0 ? o.speed_max : o.colour == "speed" ? run_speed_scale(o.run_dir) : 0;
    const bool find_vmax = o.colour == "speed" && vmax <= 0;
    for (const auto& e : frames) {
      const DumpFrame f = read_lammps_dump((dir / e.dump).string());
      const auto &y = f.column("y"), &r = f.column("radius"), &vx = f.column("vx"), &vy = f.column("vy");
      d.x0 = f.xlo, d.x1 = f.xhi;
      for (std::size_t i = 0; i < y.size(); ++i) {
        d.y0 = std::min(d.y0, y[i] - r[i]), d.y1 = std::max(d.y1, y[i] + r[i]);
        if (find_vmax) vmax = std::max(vmax, std::hypot(vx[i], vy[i]));
      }
    }
    const fs::path fdir = o.frames_dir.empty() ? dir / "movie" : fs::path(o.frames_dir);
    fs::create_directories(fdir);
    for (const auto& f : fs::directory_iterator(fdir))
      if (f.path().filename().string().rfind("frame_", 0) == 0) fs::remove(f.path());
    CrackMapOptions mo;
    mo.width_px = o.width;
    Progress prog("movie", static_cast<std::int64_t>(frames.size()), 1);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const DumpFrame f = read_lammps_dump((dir / frames[k].dump).string());
      const auto &x = f.column("x"), &y = f.column("y"), &r = f.column("radius");
      std::vector<Rgb> c(x.size());
      if (o.colour == "broken") {
        const auto& b = f.column("broken");
        for (std::size_t i = 0; i < c.size(); ++i) c[i] = broken_colour(b[i]);
      } else if (o.colour == "speed") {
        const auto &vx = f.column("vx"), &vy = f.column("vy");
        for (std::size_t i = 0; i < c.size(); ++i) c[i] = speed_colour(std::hypot(vx[i], vy[i]), vmax);
      } else {
        const auto& t = f.column("type");  // group + 1
        for (std::size_t i = 0; i < c.size(); ++i) c[i] = group_colour(t[i] - 1);
      }
      mo.title = fmt::format("t = {:.4e} s   step {}   {}   colour: {}", frames[k].time, f.step, frames[k].tag,
                             o.colour == "speed" ? fmt::format("speed 0 .. {:.3g} m/s", vmax) : o.colour);
      write_frame_png((fdir / fmt::format("frame_{:05d}.png", k)).string(), x, y, r, c, d, mo);
      prog.update(static_cast<std::int64_t>(k + 1), fmt::format("frame {}/{}", k + 1, frames.size()));
    }
    prog.finish(fmt::format("{} frames in {}", frames.size(), fdir.string()));
    if (frames.size() < 2 * static_cast<std::size_t>(o.fps)) {
      const double iv = run_snapshot_interval(o.run_dir);
      fmt::print(stderr, "note: only {} frames ({:.2g} s of movie); {}\n", frames.size(),
                 static_cast<double>(frames.size()) / o.fps,
                 iv > 0 ? fmt::format("a smaller output.snapshot_interval than this run's {:g} s gives more", iv)
                        : "for a smooth movie run with --set output.snapshot_interval=1e-4 (a snapshot every 1e-4 s "
                          "of simulated time)");
    }
    if (o.frames_only) return 0;
    if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {
      fmt::print(stderr, "error: ffmpeg not found (apt-get install ffmpeg); the frames are in {}\n", fdir.string());
      return 1;
    }
    const std::string out = o.out.empty() ? (dir / "movie.mp4").string() : o.out;
    // Even frame size for yuv420p (what players expect from H.264).
    const std::string cmd = fmt::format(
        "ffmpeg -y -loglevel error -framerate {} -i {} -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white' -c:v libx264 "
        "-pix_fmt yuv420p -r {} {}",
        o.fps, quoted((fdir / "frame_%05d.png").string()), o.fps, quoted(out));
    if (std::system(cmd.c_str()) != 0) {
      fmt::print(stderr, "error: ffmpeg failed: {}\n", cmd);
      return 1;
    }
    fmt::print("movie: {} ({} frames at {} fps, {:.2f} s); frames in {}\n", out, frames.size(), o.fps,
               static_cast<double>(frames.size()) / o.fps, fdir.string());
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}

}  // namespace crumble
