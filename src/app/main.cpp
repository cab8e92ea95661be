// crumble: command line entry point (CLI11).
#include <CLI/CLI.hpp>

#include "app/analysis_commands.hpp"
#include "app/commands.hpp"
#include "core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"crumble: DEM of adhesive powders and their fracture (Matsui et al. 2010)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "crumble " + crumble::version_text());

  crumble::RunOptions ro;
  auto* run = app.add_subcommand("run", "run a case: a particle file and stages, or the paper's experiment");
  run->add_option("case", ro.case_file, "case TOML file")->check(CLI::ExistingFile);
  run->add_option("--resume", ro.resume_dir, "continue the run in this directory from its last checkpoint")
      ->check(CLI::ExistingDirectory);
  run->add_flag("--previous", ro.previous,
                "with --resume: continue from checkpoint.prev.bin, the checkpoint before the newest (when that one is "
                "damaged); the newest is kept as checkpoint.rejected.bin");
  run->add_option("--from", ro.from,
                  "a new run (--out) continuing this checkpoint of another run, e.g. RUN/checkpoint_end_relax.bin, "
                  "with that run's config; --set may change the stages still to run, analysis.* and output.*")
      ->check(CLI::ExistingFile);
  run->add_option("--out", ro.out_dir, "run directory (default runs/<case name>)");
  run->add_option("--threads", ro.threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  run->add_flag("--force", ro.force, "overwrite an existing run directory");
  run->add_option("--set", ro.sets, "override a parameter: key=value (repeatable); see `crumble params`");

  crumble::BenchOptions bo;
  auto* bench = app.add_subcommand("bench", "throughput of the step (40,000 powders): hex lattice or a sheared packing");
  bench->add_option("--system", bo.system,
                    "lattice: equal powders, every pair touching, no rebuilds (the LAMMPS comparison); packing: "
                    "Delta = 3 dense packing, black layer fixed, gray driven at V_e, run defaults")
      ->check(CLI::IsMember({"lattice", "packing"}));
  bench->add_option("--threads", bo.threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  bench->add_option("--chi", bo.chi, "adhesion chi [%] (default 0 for lattice, 1 for packing)")
      ->check(CLI::Range(0.0, 50.0));
  bench->add_option("--delta", bo.delta, "packing: Delta [%]")->check(CLI::Range(0.0, 30.0));
  bench->add_option("--seed", bo.seed, "packing: seed of the radii");
  bench->add_option("--steps", bo.steps, "timed steps")->check(CLI::Range(1L, 100000000L));
  bench->add_option("--warmup", bo.warmup, "warm-up steps (default 100 for lattice, 5000 for packing)")
      ->check(CLI::Range(0L, 100000000L));
  bench->add_option("--per-row", bo.per_row, "powders per row")->check(CLI::Range(4, 100000));
  bench->add_option("--rows", bo.rows, "rows (even)")->check(CLI::Range(4, 100000));
  bench->add_flag("--json", bo.json, "print one JSON object");
  bench->add_option("--from", bo.from,
                    "a run's checkpoint (e.g. RUN/checkpoint_end_relax.bin): time the steps of its next stage as the run "
                    "takes them (walls, drive, checks, timeseries; no checkpoints, snapshots or crack analysis); "
                    "--system and its options are then unused")
      ->check(CLI::ExistingFile);

  auto* params = app.add_subcommand("params", "list every parameter with unit, default, bounds, description");

  std::string an_dir;
  std::vector<std::string> an_sets;
  auto* analyze = app.add_subcommand("analyze", "recompute the crack analysis of a finished run (other thresholds)");
  analyze->add_option("rundir", an_dir, "run directory")->required()->check(CLI::ExistingDirectory);
  analyze->add_option("--set", an_sets, "analysis.KEY=VALUE (repeatable)");

  std::string sw_file, sw_out;
  bool sw_nofig = false, sw_tables = false;
  auto* sweep = app.add_subcommand("sweep", "grid of runs over chi, Delta and seeds (local cores, or mpirun ranks)");
  sweep->add_option("sweep", sw_file, "sweep TOML file")->required()->check(CLI::ExistingFile);
  sweep->add_option("--out", sw_out, "sweep directory (default: the file's 'out' or runs/<name>)");
  sweep->add_flag("--no-figures", sw_nofig, "tables only");
  sweep->add_flag("--tables-only", sw_tables,
                  "start no run: the tables (and figures) of the runs finished so far, the others 'pending'");

  std::string bc_csv, bc_domain;
  bool bc_periodic = false;
  auto* boxcount = app.add_subcommand("boxcount", "box-counting fractal dimension of points or discs in a CSV");
  boxcount->add_option("points", bc_csv, "CSV with header x,y and optional radius")->required();
  boxcount->add_option("--domain", bc_domain, "x0,x1,y0,y1 (default: bounding box)");
  boxcount->add_flag("--periodic-x", bc_periodic, "periodic in x over the domain width");

  crumble::MovieOptions mv;
  auto* movie = app.add_subcommand("movie", "render a run's snapshots to PNG frames and an MP4 (ffmpeg)");
  movie->add_option("rundir", mv.run_dir, "run directory")->required()->check(CLI::ExistingDirectory);
  movie->add_option("--colour", mv.colour, "broken (contacts lost in fracture), speed or group")
      ->check(CLI::IsMember({"broken", "speed", "group"}));
  movie->add_option("--stage", mv.stage, "only the snapshots of this stage type (e.g. fracture)");
  movie->add_option("--fps", mv.fps, "frames per second")->check(CLI::Range(1, 240));
  movie->add_option("--width", mv.width, "frame width in pixels")->check(CLI::Range(16, 8000));
  movie->add_option("--speed-max", mv.speed_max, "top of the speed colour scale [m/s] (default: the gray layer's speed)")
      ->check(CLI::PositiveNumber);
  movie->add_option("--out", mv.out, "MP4 file (default RUNDIR/movie.mp4)");
  movie->add_option("--frames", mv.frames_dir, "frames directory (default RUNDIR/movie)");
  movie->add_flag("--frames-only", mv.frames_only, "PNG frames only, no MP4");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (*run) return crumble::run_command(ro);
  if (*bench) return crumble::bench_command(bo);
  if (*params) return crumble::params_command();
  if (*sweep) return crumble::sweep_command(sw_file, sw_out, !sw_nofig, sw_tables);
  if (*analyze) return crumble::analyze_command(an_dir, an_sets);
  if (*movie) return crumble::movie_command(mv);
  if (*boxcount) return crumble::boxcount_command(bc_csv, bc_domain, bc_periodic);
  return 2;
}
