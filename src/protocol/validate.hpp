#pragma once
// Consistency checks across parameters, before any work starts (exit code 2).
#include "core/parameters.hpp"

namespace crumble {

// Throws ConfigError naming the keys involved and what would be consistent.
void validate_case(const ParamSet& ps);

}  // namespace crumble
