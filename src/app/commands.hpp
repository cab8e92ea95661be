#pragma once
// The subcommands of the `crumble` executable. Each returns the process exit code:
// 0 success, 1 runtime failure, 2 bad input (config, arguments, files, a damaged or
// foreign checkpoint), 128 + N stopped cleanly by signal N (SIGTERM: 143, SIGINT: 130).
#include <cstdint>
#include <string>
#include <vector>

#include "core/parameters.hpp"

namespace crumble {

struct RunOptions {
  std::string case_file;
  std::string out_dir;  // empty: runs/<case stem>
  int threads = 0;      // 0: OpenMP default
  bool force = false;
  std::string resume_dir;  // non-empty: continue this run from its checkpoint
  bool previous = false;   // with resume_dir: from checkpoint.prev.bin, the one before the newest
  std::string from;        // non-empty: a new run (out_dir) continuing this checkpoint of another run
  std::vector<std::string> sets;
};
int run_command(const RunOptions& o);
// A fresh run directory: emptied when force, with the resolved config.toml.
void start_run_dir(const ParamSet& ps, const std::string& out, bool force);

struct BenchOptions {
  std::string system = "lattice";
  int threads = 0;
  double chi = -1.0;  // < 0: the system's default
  double delta = 3.0;
  std::uint64_t seed = 1;
  long steps = 2000;
  long warmup = -1;   // < 0: the system's default
  bool json = false;
  int per_row = 200, rows = 200;
  std::string from;   // a run's checkpoint: time its stage from there instead (no files written to the run)
};
int bench_command(const BenchOptions& o);

int params_command();

// tables_only: no run started; the tables (and figures) of the runs finished so far.
int sweep_command(const std::string& file, const std::string& out, bool figures, bool tables_only = false);

int analyze_command(const std::string& dir, const std::vector<std::string>& sets);

struct MovieOptions {
  std::string run_dir;
  std::string colour = "broken";  // broken, speed or group
  std::string stage;              // only this stage's snapshots (empty: all)
  std::string out;                // MP4 path (default RUNDIR/movie.mp4)
  std::string frames_dir;         // PNG frames (default RUNDIR/movie/)
  int fps = 25;
  int width = 800;
  double speed_max = 0;  // speed colour scale [m/s]; 0: the run's gray-layer speed
  bool frames_only = false;
};
int movie_command(const MovieOptions& o);

}  // namespace crumble
