#pragma once
// `free` stage: integrate for a given duration, nothing driven.
#include "core/parameters.hpp"
#include "integrate/engine.hpp"
#include "protocol/run_context.hpp"

namespace crumble {

struct StageResult {
  std::string type;
  std::int64_t steps = 0;
  double sim_time = 0.0;
  double wall_seconds = 0.0;
  std::string end_reason;
};

// Advances the engine, writes trajectory rows every ctx.trajectory_every steps.
StageResult run_free_stage(Engine& e, const StageConfig& st, RunContext& ctx);

// Steps the engine n times with trajectory output and progress (used by all stages).
void advance(Engine& e, std::int64_t n, RunContext& ctx, const std::string& label, std::int64_t total_for_progress);

}  // namespace crumble
