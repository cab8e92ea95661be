#include <omp.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "io/config.hpp"
#include "protocol/free_stage.hpp"
#include "protocol/setup.hpp"

namespace crumble {

namespace fs = std::filesystem;

int run_command(const RunOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  ParamSet ps;
  Engine e;
  std::string dt_reason;
  std::string out = o.out_dir.empty() ? (fs::path("runs") / fs::path(o.case_file).stem()).string() : o.out_dir;
  try {
    ps = load_config(o.case_file);
    for (const auto& s : o.sets) apply_override(ps, s);
    if (ps.stages.empty()) throw ConfigError(fmt::format("{}: no [[stage]] given; nothing to run", o.case_file));
    dt_reason = setup_file_case(e, ps);
    if (fs::exists(out) && !fs::is_empty(out) && !o.force)
      throw ConfigError(fmt::format("run directory '{}' exists; use --force to overwrite it, or --out DIR", out));
  } catch (const ConfigError& err) {
    fmt::print(stderr, "error: {}\n", err.what());
    return 2;
  }
  try {
    if (o.force && fs::exists(out)) fs::remove_all(out);
    fs::create_directories(out);
    std::ofstream(fs::path(out) / "config.toml") << to_toml(ps);
    Log log((fs::path(out) / "log.txt").string());
    log.info("crumble {} run {} -> {}", CRUMBLE_VERSION, o.case_file, out);
    log.info("{} powders, {} thread(s)", e.p.size(), omp_get_max_threads());
    log.info("{}", dt_reason);
    RunContext ctx;
    ctx.out_dir = out;
    ctx.ps = &ps;
    ctx.log = &log;
    ctx.trajectory_every = ps.integer("output.trajectory_every");
    ctx.progress_every = ps.integer("output.progress_every");
    if (ctx.trajectory_every > 0) ctx.trajectory = std::make_unique<TrajectoryCsv>((fs::path(out) / "trajectory.csv").string());
    const auto t0 = std::chrono::steady_clock::now();
    e.init();
    if (ctx.trajectory) ctx.trajectory->write(e.step_count, e.time, e.p);
    std::string stages_json;
    for (const auto& st : ps.stages) {
      StageResult r;
      if (st.type == "free") r = run_free_stage(e, st, ctx);
      else throw std::runtime_error(fmt::format("stage type '{}' is not runnable on a particle-file case", st.type));
      log.info("stage {} ended: {} after {} steps, {:.6g} s simulated, {:.3f} s wall", r.type, r.end_reason, r.steps,
               r.sim_time, r.wall_seconds);
      stages_json += fmt::format("{}{{\"type\": \"{}\", \"steps\": {}, \"sim_time\": {:.17g}, \"wall_seconds\": {:.6g}, "
                                 "\"end\": \"{}\"}}",
                                 stages_json.empty() ? "" : ", ", r.type, r.steps, r.sim_time, r.wall_seconds,
                                 r.end_reason);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ofstream(fs::path(out) / "summary.json")
        << fmt::format("{{\"crumble_version\": \"{}\", \"case\": \"{}\", \"particles\": {}, \"dt\": {:.17g}, "
                       "\"steps\": {}, \"wall_seconds\": {:.6g}, \"threads\": {}, \"stages\": [{}]}}\n",
                       CRUMBLE_VERSION, o.case_file, e.p.size(), e.set.dt, e.step_count, wall, omp_get_max_threads(),
                       stages_json);
    log.info("results in {}/ (config.toml, log.txt, summary.json{})", out, ctx.trajectory ? ", trajectory.csv" : "");
  } catch (const std::exception& err) {
    fmt::print(stderr, "error: {}\n", err.what());
    return 1;
  }
  return 0;
}

}  // namespace crumble
