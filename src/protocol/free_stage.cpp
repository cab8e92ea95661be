#include "protocol/free_stage.hpp"

#include <chrono>
#include <cmath>

#include "io/progress.hpp"

namespace crumble {

void advance(Engine& e, std::int64_t n, RunContext& ctx, const std::string& label, std::int64_t total) {
  Progress prog(label, total, ctx.progress_every);
  for (std::int64_t k = 0; k < n; ++k) {
    e.step();
    if (ctx.trajectory && ctx.trajectory_every > 0 && e.step_count % ctx.trajectory_every == 0)
      ctx.trajectory->write(e.step_count, e.time, e.p);
    prog.update(k + 1);
  }
}

StageResult run_free_stage(Engine& e, const StageConfig& st, RunContext& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  StageResult r;
  r.type = "free";
  const double duration = st.real("duration");
  r.steps = static_cast<std::int64_t>(std::llround(duration / e.set.dt));
  ctx.log->info("stage free: {:.6g} s = {} steps of {:.6g} s", duration, r.steps, e.set.dt);
  advance(e, r.steps, ctx, "free", r.steps);
  r.sim_time = r.steps * e.set.dt;
  r.end_reason = "duration reached";
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace crumble
