#include <omp.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/commands.hpp"
#include "core/stop_request.hpp"
#include "core/version.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/run_lock.hpp"
#include "protocol/experiment.hpp"
#include "protocol/resources.hpp"
#include "protocol/validate.hpp"

namespace crumble {

namespace fs = std::filesystem;

void start_run_dir(const ParamSet& ps, const std::string& out, bool force) {
  if (force && fs::exists(out)) clear_run_dir(out);  // the lock file stays: the caller holds it
  fs::create_directories(out);
  // The resolved set; relative paths in it are kept relative to the case file.
  ParamSet resolved = ps;
  if (!resolved.text("particles.file").empty()) {
    fs::path pf(resolved.text("particles.file"));
    if (pf.is_relative()) resolved.set("particles.file", fs::absolute(fs::path(ps.base_dir) / pf).string());
  }
  const std::string text = to_toml(resolved);
  write_file_atomic((fs::path(out) / "config.toml").string(), std::vector<char>(text.begin(), text.end()));
}

namespace {
// The step of an intact checkpoint DIR/NAME, or throws CheckpointError. Writes nothing.
std::int64_t verify_checkpoint(const ParamSet& ps, const std::string& dir, const std::string& name) {
  Log quiet;
  quiet.quiet = true;
  return Experiment::load(ps, dir, name, quiet).engine().step_count;
}

// Which checkpoint --resume continues from; throws ConfigError (exit 2, nothing changed)
// when the newest is damaged, naming the one before it if that one is intact.
std::string pick_checkpoint(const ParamSet& ps, const std::string& dir, bool previous) {
  const std::string newest = "checkpoint.bin", prev = "checkpoint.prev.bin";
  const fs::path d(dir);
  if (previous) {
    if (!fs::exists(d / prev)) throw ConfigError(fmt::format("--previous: {} does not exist", (d / prev).string()));
    verify_checkpoint(ps, dir, prev);
    return prev;
  }
  std::string problem;
  try {
    if (fs::exists(d / newest)) {
      verify_checkpoint(ps, dir, newest);
      return newest;
    }
    problem = fmt::format("--resume {}: no checkpoint.bin yet", dir);
  } catch (const CheckpointError& err) {
    problem = err.what();
  }
  std::string offer;
  if (fs::exists(d / prev)) {
    try {
      const auto step = verify_checkpoint(ps, dir, prev);
      offer = fmt::format("; the checkpoint before it, {} (step {}), is intact: continue from it with crumble run "
                          "--resume {} --previous",
                          (d / prev).string(), step, dir);
    } catch (const CheckpointError& err) {
      offer = fmt::format("; the checkpoint before it is not usable either ({})", err.what());
    }
  } else {
    offer = "; there is no earlier checkpoint (checkpoint.prev.bin): start the run again with --force";
  }
  throw ConfigError(problem + offer);
}

// --from: the parameters that made the checkpoint stay as they were; only those of the
// stages still to run (from first_open on), analysis.* and output.* may change. Throws
// ConfigError naming the first key that would change the checkpoint's past.
void check_branch(const ParamSet& was, const ParamSet& now, std::size_t first_open, bool layers_picked,
                  const std::string& from) {
  std::string open;
  for (std::size_t k = first_open; k < now.stages.size(); ++k) open += (open.empty() ? "" : ", ") + now.stages[k].type;
  const std::string allowed = fmt::format("with --from only stage.* of the stages still to run ({}), analysis.*, "
                                          "output.*{} can change",
                                          open.empty() ? "none" : open,
                                          layers_picked ? "" : " and boundary.* (the layers are not picked yet)");
  for (const auto& [k, v] : now.values) {
    if (k.rfind("analysis.", 0) == 0 || k.rfind("output.", 0) == 0) continue;
    if (!layers_picked && k.rfind("boundary.", 0) == 0) continue;
    const auto it = was.values.find(k);
    if (it == was.values.end() || it->second != v)
      throw ConfigError(fmt::format("--from {}: '{}' would change how the checkpoint was made; {}", from, k, allowed));
  }
  for (std::size_t s = 0; s < first_open && s < now.stages.size(); ++s) {
    const auto& a = was.stages[s].values;
    const auto& b = now.stages[s].values;
    std::set<std::string> keys;
    for (const auto& [k, v] : a) keys.insert(k);
    for (const auto& [k, v] : b) keys.insert(k);
    for (const auto& k : keys)
      if (!a.count(k) || !b.count(k) || a.at(k) != b.at(k))
        throw ConfigError(fmt::format("--from {}: 'stage.{}.{}' would change stage {} ({}), which the checkpoint has "
                                      "begun or done; {}",
                                      from, now.stages[s].type, k, s + 1, now.stages[s].type, allowed));
  }
}

// --from: the values of the stages still to run (and analysis.*) that the run keeps from
// its source's config where this build's defaults differ, e.g. an older run's
// stage.relax.cycles; "" if none. A --from run keeps its source's config silently otherwise.
std::string kept_from_source(const ParamSet& now, std::size_t first_open, const std::vector<std::string>& sets) {
  auto set_here = [&](const std::string& key) {
    for (const auto& s : sets)
      if (s.rfind(key + "=", 0) == 0) return true;
    return false;
  };
  std::string toml;
  for (const auto& st : now.stages) toml += fmt::format("[[stage]]\ntype = \"{}\"\n", st.type);
  const ParamSet def = parse_config(toml, "defaults", ".");
  std::vector<std::string> out;
  auto differs = [&](const std::string& key, const ParamValue& v, const ParamValue& d) {
    if (v != d) out.push_back(fmt::format("{} = {} (default {})", key, to_toml_literal(v), to_toml_literal(d)));
  };
  for (const auto& [k, v] : now.values)
    if (k.rfind("analysis.", 0) == 0 && def.values.count(k) && !set_here(k)) differs(k, v, def.values.at(k));
  for (std::size_t s = first_open; s < now.stages.size() && s < def.stages.size(); ++s)
    for (const auto& [k, v] : now.stages[s].values)
      if (const auto key = "stage." + now.stages[s].type + "." + k; def.stages[s].values.count(k) && !set_here(key))
        differs(key, v, def.stages[s].values.at(k));
  return out.empty() ? std::string() : fmt::format("{}", fmt::join(out, ", "));
}

// The new run directory of --from: the checkpoint as its checkpoint.bin, and the rows,
// snapshots and stage-end checkpoints (of the stages done in it: the states the analysis
// reads, e.g. the relaxation's start) the source run had written up to it (the resume
// cuts the rows after it).
void seed_branch(const fs::path& src, const std::string& from, const fs::path& out,
                 const std::vector<std::pair<double, std::string>>& snapshots, const std::vector<StageRecord>& done) {
  fs::copy_file(from, out / "checkpoint.bin", fs::copy_options::overwrite_existing);
  for (const auto& d : done) {
    const std::string name = "checkpoint_end_" + d.type + ".bin";
    if (fs::exists(src / name)) fs::copy_file(src / name, out / name, fs::copy_options::overwrite_existing);
  }
  for (const char* name : {"timeseries.csv", "fracture_progress.csv", "trajectory.csv"})
    if (fs::exists(src / name)) fs::copy_file(src / name, out / name, fs::copy_options::overwrite_existing);
  for (const auto& [t, file] : snapshots) {
    fs::create_directories((out / file).parent_path());
    for (const auto& f : {fs::path(file), fs::path(file).replace_extension(".dump")})
      if (fs::exists(src / f)) fs::copy_file(src / f, out / f, fs::copy_options::overwrite_existing);
  }
}
}  // namespace

int run_command(const RunOptions& o) {
  install_stop_handlers();
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const bool resuming = !o.resume_dir.empty(), branching = !o.from.empty();
  const std::string out = resuming ? o.resume_dir
                          : o.out_dir.empty() ? (fs::path("runs") / fs::path(o.case_file).stem()).string()
                                              : o.out_dir;
  ParamSet ps, from_ps;
  std::string checkpoint;
  std::int32_t branch_step = 0;  // --from: the stage index the checkpoint is in
  std::size_t first_open = 0;    // --from: the first stage still to run from its start
  std::vector<std::pair<double, std::string>> snapshots;
  std::vector<StageRecord> done;  // --from: the stages done in the checkpoint
  std::optional<RunDirLock> lock;  // held until the run ends: one writer per run directory
  try {
    if (o.previous && !resuming) throw ConfigError("--previous goes with --resume DIR");
    if (branching) {
      if (resuming) throw ConfigError("--from and --resume exclude each other");
      if (!o.case_file.empty()) throw ConfigError("--from continues with the config of the checkpoint's run: give no CASE file");
      if (o.out_dir.empty()) throw ConfigError("--from needs --out DIR, the new run directory");
      const fs::path src = fs::path(o.from).parent_path();
      const auto cfg = src / "config.toml";
      if (!fs::exists(cfg))
        throw ConfigError(fmt::format("--from {}: no config.toml beside it (not a checkpoint of a run directory)", o.from));
      if (fs::exists(out) && fs::equivalent(out, src)) throw ConfigError("--from: --out must be a new directory");
      from_ps = load_config(cfg.string());
      ps = from_ps;
      for (const auto& s : o.sets) apply_override(ps, s);
      validate_case(ps);
      Log quiet;
      quiet.quiet = true;
      const auto x = Experiment::load(from_ps, src.string(), fs::path(o.from).filename().string(), quiet);
      first_open = static_cast<std::size_t>(x.state().stage + (x.state().begun ? 1 : 0));
      check_branch(from_ps, ps, first_open, x.state().layers, o.from);
      branch_step = x.state().stage;
      snapshots = x.snapshots();
      done = x.state().done;
      lock.emplace(out);
      if (!run_dir_is_empty(out) && !o.force)
        throw ConfigError(fmt::format("run directory '{}' exists; use --force to overwrite it, or --out DIR", out));
    } else if (resuming) {
      const auto cfg = fs::path(out) / "config.toml";
      if (!fs::exists(cfg)) throw ConfigError(fmt::format("--resume {}: no config.toml there (not a run directory)", out));
      lock.emplace(out);
      if (!fs::exists(fs::path(out) / "checkpoint.bin") && !fs::exists(fs::path(out) / "checkpoint.prev.bin"))
        throw ConfigError(fmt::format("--resume {}: no checkpoint.bin yet; start the run again with --force", out));
      if (!o.sets.empty()) throw ConfigError("--set cannot change a run being resumed");
      ps = load_config(cfg.string());
      checkpoint = pick_checkpoint(ps, out, o.previous);
    } else {
      if (o.case_file.empty()) throw ConfigError("run: give a CASE.toml, or --resume DIR");
      ps = load_config(o.case_file);
      for (const auto& s : o.sets) apply_override(ps, s);
      validate_case(ps);
      lock.emplace(out);
      if (!run_dir_is_empty(out) && !o.force)
        throw ConfigError(fmt::format("run directory '{}' exists; use --force to overwrite it, --resume {} to continue "
                                      "it, or --out DIR", out, out));
    }
  } catch (const ConfigError& err) {
    fmt::print(stderr, "error: {}\n", err.what());
    return 2;
  } catch (const CheckpointError& err) {  // --from a file that is no intact checkpoint
    fmt::print(stderr, "error: --from: {}\n", err.what());
    return 2;
  }
  try {
    if (!resuming) start_run_dir(ps, out, o.force);
    if (branching) seed_branch(fs::path(o.from).parent_path(), o.from, out, snapshots, done);
    Log log((fs::path(out) / "log.txt").string());
    log.info("crumble {} {} {} -> {}", version_text(), resuming ? "resume" : branching ? "run --from" : "run",
             resuming ? out : branching ? o.from : o.case_file, out);
    if (!resuming) log.info("{}", describe_estimate(estimate_run(ps, omp_get_max_threads())));
    int rc = 0;
    if (branching) {
      log.info("branched from {} (stage {} of {}; its log holds what came before){}{}", o.from, branch_step + 1,
               ps.stages.size(), o.sets.empty() ? "" : "; changed: ", fmt::join(o.sets, ", "));
      if (const auto kept = kept_from_source(ps, first_open, o.sets); !kept.empty())
        log.info("kept from the source's config, where this build's defaults differ: {}", kept);
      auto x = Experiment::resume(ps, out, log);
      rc = x.run();
    } else if (resuming) {
      if (checkpoint != "checkpoint.bin") {
        // The newest is set aside (not rotated into checkpoint.prev.bin by the next write).
        const fs::path d(out);
        if (fs::exists(d / "checkpoint.bin")) fs::rename(d / "checkpoint.bin", d / "checkpoint.rejected.bin");
        fs::copy_file(d / checkpoint, d / "checkpoint.bin", fs::copy_options::overwrite_existing);
        log.info("continuing from {} (the checkpoint before the newest); the newest is kept as checkpoint.rejected.bin",
                 checkpoint);
      }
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
  } catch (const CheckpointError& err) {
    fmt::print(stderr, "error: {}\n", err.what());
    return 2;
  } catch (const std::exception& err) {
    fmt::print(stderr, "error: {}\n", err.what());
    return 1;
  }
}

}  // namespace crumble
