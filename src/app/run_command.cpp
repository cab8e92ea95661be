#include <omp.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "io/config.hpp"
#include "protocol/experiment.hpp"
#include "protocol/validate.hpp"

namespace crumble {

namespace fs = std::filesystem;

void start_run_dir(const ParamSet& ps, const std::string& out, bool force) {
  if (force && fs::exists(out)) fs::remove_all(out);
  fs::create_directories(out);
  // The resolved set; relative paths in it are kept relative to the case file.
  ParamSet resolved = ps;
  if (!resolved.text("particles.file").empty()) {
    fs::path pf(resolved.text("particles.file"));
    if (pf.is_relative()) resolved.set("particles.file", fs::absolute(fs::path(ps.base_dir) / pf).string());
  }
  std::ofstream(fs::path(out) / "config.toml") << to_toml(resolved);
}

int run_command(const RunOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const bool resuming = !o.resume_dir.empty();
  const std::string out = resuming ? o.resume_dir
                          : o.out_dir.empty() ? (fs::path("runs") / fs::path(o.case_file).stem()).string()
                                              : o.out_dir;
  ParamSet ps;
  try {
    if (resuming) {
      const auto cfg = fs::path(out) / "config.toml";
      if (!fs::exists(cfg)) throw ConfigError(fmt::format("--resume {}: no config.toml there (not a run directory)", out));
      if (!fs::exists(fs::path(out) / "checkpoint.bin"))
        throw ConfigError(fmt::format("--resume {}: no checkpoint.bin yet; start the run again with --force", out));
      ps = load_config(cfg.string());
      if (!o.sets.empty()) throw ConfigError("--set cannot change a run being resumed");
    } else {
      if (o.case_file.empty()) throw ConfigError("run: give a CASE.toml, or --resume DIR");
      ps = load_config(o.case_file);
      for (const auto& s : o.sets) apply_override(ps, s);
      validate_case(ps);
      if (fs::exists(out) && !fs::is_empty(out) && !o.force)
        throw ConfigError(fmt::format("run directory '{}' exists; use --force to overwrite it, --resume {} to continue "
                                      "it, or --out DIR", out, out));
    }
  } catch (const ConfigError& err) {
    fmt::print(stderr, "error: {}\n", err.what());
    return 2;
  }
  try {
    if (!resuming) start_run_dir(ps, out, o.force);
    Log log((fs::path(out) / "log.txt").string());
    log.info("crumble {} {} {} -> {}", CRUMBLE_VERSION, resuming ? "resume" : "run", resuming ? out : o.case_file, out);
    int rc = 0;
    if (resuming) {
      auto x = Experiment::resume(ps, out, log);
      rc = x.run();
    } else {
      Experiment x(ps, out, log);
      rc = x.run();
    }
    if (rc == 0) log.info("results in {}/: summary.json, timeseries.csv, snapshots/ (VTU for ParaView: snapshots.pvd; "
                          ".dump for OVITO), log.txt, config.toml", out);
    if (rc == 0)
      log.info("movie: `crumble movie {}` renders its snapshots to {}/movie.mp4{}", out, out,
               ps.real("output.snapshot_interval") > 0
                   ? std::string()
                   : " (stage ends only here; add --set output.snapshot_interval=1e-4 for a smooth one)");
    return rc;
  } catch (const ConfigError& err) {
    fmt::print(stderr, "error: {}\n", err.what());
    return 2;
  } catch (const std::exception& err) {
    fmt::print(stderr, "error: {}\n", err.what());
    return 1;
  }
}

}  // namespace crumble
