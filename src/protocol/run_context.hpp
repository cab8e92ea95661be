#pragma once
// What a stage needs besides the engine: output directory, log, writers, settings.
#include <cstdint>
#include <memory>
#include <string>

#include "core/parameters.hpp"
#include "io/log.hpp"
#include "io/trajectory_csv.hpp"

namespace crumble {

struct RunContext {
  std::string out_dir;
  const ParamSet* ps = nullptr;
  Log* log = nullptr;
  std::unique_ptr<TrajectoryCsv> trajectory;  // null when output.trajectory_every = 0
  std::int64_t trajectory_every = 0;
  std::int64_t progress_every = 0;
};

}  // namespace crumble
