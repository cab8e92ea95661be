#pragma once
// A sweep: a grid over chi, Delta and seeds on top of a base run config. Each grid
// point is one `crumble run` in its own directory; finished runs are kept, interrupted
// ones resume from their checkpoints.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace crumble {

struct SweepPoint {
  double chi = 0, delta = 0;
  long seed = 1;
  std::string name;  // run directory name inside the sweep directory
};

struct SweepPlan {
  std::string base;                 // base run config (absolute path)
  std::string out;                  // sweep directory
  std::vector<SweepPoint> points;
  std::vector<std::string> sets;    // key=value overrides for every run
  int threads_per_run = 1;
  int parallel = 0;                 // local concurrent runs (0: cores / threads_per_run)
  // Non-empty: every run continues the checkpoint from_checkpoint of the run of the same
  // name in this other sweep directory (crumble run --from), instead of starting anew.
  std::string from;
  std::string from_checkpoint;
};

// Reads SWEEP.toml; throws ConfigError naming the bad key or value.
SweepPlan load_sweep(const std::string& path, const std::string& out_override);
// The command line of one run: fresh (or --from the source sweep's run), or --resume
// when a checkpoint exists; empty when the run is already done (summary.json present).
std::vector<std::string> run_arguments(const SweepPlan& plan, const SweepPoint& pt, const std::string& exe);
// Runs one point as a child process (stdout/stderr to <run>.console.txt); returns its exit code.
int run_point(const SweepPlan& plan, const SweepPoint& pt, const std::string& exe);
// sweep.csv (one row per run), summary.csv (mean and sample standard deviation over
// the seeds of each chi, Delta) and breakpoints.csv (Delta_g per chi from the seed-mean
// S_f(Delta), with a bootstrap over seeds: mean, sd, 16th and 84th percentiles).
// Returns the points without a summary.json (status "failed" in sweep.csv, or "pending"
// when `partial`: the tables of a sweep still running, `crumble sweep --tables-only`).
std::vector<std::string> write_sweep_tables(const SweepPlan& plan, bool partial = false);

struct MeanSd {
  double mean = 0, sd = 0;  // sd: sample standard deviation (n - 1), 0 below two values
};
MeanSd mean_sd(const std::vector<double>& v);
// Breakpoints of `samples` bootstrap resamples: at each Delta its seeds' values drawn
// with replacement, the fit made on their means. Reproducible from `seed`.
std::vector<double> bootstrap_breakpoint(const std::map<double, std::vector<double>>& by_delta, int samples,
                                         std::uint64_t seed);

}  // namespace crumble
