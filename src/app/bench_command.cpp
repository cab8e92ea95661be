#include <omp.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "contact/pair_block.hpp"

#include "app/commands.hpp"
#include "core/host.hpp"
#include "core/version.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/json.hpp"
#include "protocol/bench_system.hpp"
#include "protocol/experiment.hpp"

namespace crumble {

namespace {

namespace fs = std::filesystem;

// The host and the build, for every figure (docs/performance.md names them beside each).
std::string host_json() {
  const HostCpu& c = host_cpu();
  return fmt::format("\"cpu\": {}, \"cpu_family\": {}, \"cpu_model\": {}, \"crumble_version\": {}, \"crumble_commit\": {}",
                     json_str(c.name), c.family, c.model, json_str(CRUMBLE_VERSION), json_str(build_commit()));
}

// The steps of a real run: its checkpoint's next stage, in a scratch copy of the run
// (the run directory is only read), with the outputs that are not the step turned off.
int bench_from(const BenchOptions& o) {
  const fs::path ck(o.from);
  const fs::path cfg = ck.parent_path() / "config.toml";
  // The scratch copy goes however this ends.
  struct Scratch {
    fs::path dir;
    ~Scratch() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } const scratch{fs::temp_directory_path() / fmt::format("crumble_bench_{}", ::getpid())};
  const fs::path& tmp = scratch.dir;
  try {
    if (!fs::exists(cfg)) throw ConfigError(fmt::format("{}: no config.toml beside the checkpoint", ck.string()));
    ParamSet ps = load_config(cfg.string());
    for (const char* s : {"output.checkpoint_every=0", "output.snapshot_every=0", "output.snapshot_interval=0",
                          "output.trajectory_every=0", "analysis.progress_strain=0"})
      apply_override(ps, s);
    fs::create_directories(tmp);
    fs::copy_file(ck, tmp / ck.filename(), fs::copy_options::overwrite_existing);
    Log quiet;
    quiet.quiet = true;
    auto x = Experiment::resume(ps, tmp.string(), quiet, ck.filename().string());
    if (x.finished()) throw ConfigError(fmt::format("{}: the run has no stage left to time", ck.string()));
    const auto stage_at = x.state().stage;
    const std::string stage = ps.stages.at(static_cast<std::size_t>(stage_at)).type;
    const long warmup = o.warmup >= 0 ? o.warmup : 1000;
    if (x.run(warmup) != 0) throw std::runtime_error("the warm-up failed (see the message above)");
    Engine& e = x.engine();
    const auto r0 = e.rebuilds;
    const auto s0 = e.step_count;
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = x.run(o.steps);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto taken = e.step_count - s0;
    if (rc != 0) throw std::runtime_error("the timed steps failed (see the message above)");
    const bool same_stage = !x.finished() && x.state().stage == stage_at;
    const double n = static_cast<double>(e.p.size());
    const double pss = n * static_cast<double>(taken) / sec;
    const int threads = omp_get_max_threads();
    if (o.json) {
      fmt::print("{{\"system\": \"from\", \"checkpoint\": \"{}\", \"stage\": \"{}\", \"particles\": {}, \"steps\": {}, "
                 "\"threads\": {}, \"seconds\": {:.6g}, \"ms_per_step\": {:.6g}, \"particle_steps_per_second\": {:.6g}, "
                 "\"contacts\": {}, \"rebuilds\": {}, \"same_stage\": {}, \"lanes\": \"{}\", {}}}\n",
                 ck.string(), stage, e.p.size(), taken, threads, sec, 1e3 * sec / static_cast<double>(taken), pss,
                 e.touching, e.rebuilds - r0, same_stage ? "true" : "false", lane_set_name(lane_set()), host_json());
    } else {
      fmt::print("crumble bench (from {}, stage {}): {} powders, {} steps, {} thread(s), pair loop with {} lanes\n",
                 ck.string(), stage, e.p.size(), taken, threads, lane_set_name(lane_set()));
      fmt::print("  {:.4g} s, {:.4g} ms/step, {:.4g} M particle-steps/s\n", sec,
                 1e3 * sec / static_cast<double>(taken), pss / 1e6);
      fmt::print("  contacts {}, list rebuilds {}\n", e.touching, e.rebuilds - r0);
      fmt::print("  CPU {}, crumble {}\n", host_cpu().label(), version_text());
      if (!same_stage) fmt::print("  note: the stage ended within the timed steps; the rate mixes stages\n");
    }
    return 0;
  } catch (const ConfigError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const CheckpointError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}

}  // namespace

int bench_command(const BenchOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  if (!o.from.empty()) return bench_from(o);
  if (o.system == "lattice" && o.rows % 2 != 0) {
    fmt::print(stderr, "error: --rows must be even for a periodic hexagonal lattice (got {})\n", o.rows);
    return 2;
  }
  const bool packing = o.system == "packing";
  const double chi = o.chi >= 0 ? o.chi : (packing ? PackingSpec{}.chi : BenchSpec{}.chi);
  const long warmup = o.warmup >= 0 ? o.warmup : (packing ? 5000 : 100);
  Engine e;
  if (packing) {
    PackingSpec s;
    s.per_row = o.per_row;
    s.rows = o.rows;
    s.delta = o.delta;
    s.chi = chi;
    s.seed = o.seed;
    make_packing_system(e, s);
  } else {
    BenchSpec s;
    s.chi = chi;
    s.per_row = o.per_row;
    s.rows = o.rows;
    make_bench_system(e, s);
  }
  e.run(warmup);
  const auto r0 = e.rebuilds;
  const auto t0 = std::chrono::steady_clock::now();
  e.run(o.steps);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(e.p.size());
  const double pss = n * static_cast<double>(o.steps) / sec;
  const int threads = omp_get_max_threads();
  if (o.json) {
    fmt::print(
        "{{\"system\": \"{}\", \"particles\": {}, \"steps\": {}, \"threads\": {}, \"chi\": {}, \"seconds\": {:.6g}, "
        "\"ms_per_step\": {:.6g}, \"particle_steps_per_second\": {:.6g}, \"contacts\": {}, \"pairs_listed\": {}, "
        "\"rebuilds\": {}, \"lanes\": \"{}\", \"sums\": \"{}\", {}}}\n",
        o.system, e.p.size(), o.steps, threads, chi, sec, 1e3 * sec / o.steps, pss, e.touching, e.contacts().size(),
        e.rebuilds - r0, lane_set_name(lane_set()), sum_variant_name(sum_variant()), host_json());
  } else {
    fmt::print("crumble bench ({}): {} powders, {} steps, chi = {}%, {} thread(s), pair loop with {} lanes, sums {}\n",
               o.system, e.p.size(), o.steps, chi, threads, lane_set_name(lane_set()), sum_variant_reason());
    fmt::print("  {:.4g} s, {:.4g} ms/step, {:.4g} M particle-steps/s\n", sec, 1e3 * sec / o.steps, pss / 1e6);
    fmt::print("  contacts {} (listed pairs {}), list rebuilds {}\n", e.touching, e.contacts().size(), e.rebuilds - r0);
    fmt::print("  CPU {}, crumble {}\n", host_cpu().label(), version_text());
  }
  return 0;
}

}  // namespace crumble
