// The particle CSV reader and the placement checks on what it reads: a set of powders
// or a ConfigError, never a crash, hang or sanitizer report.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/parameters.hpp"
#include "io/particle_csv.hpp"
#include "protocol/input_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    std::vector<std::size_t> lines;
    const auto p = crumble::parse_particle_csv(in, "fuzz.csv", 2.48e3, &lines);
    if (lines.size() != p.size()) __builtin_trap();
    for (bool closed : {true, false}) {
      crumble::PlacementRules r;
      r.max_overlap = 0.2;
      r.closed_y = closed;
      r.skin = 1e-5;
      r.name = [&](std::size_t k) { return "fuzz.csv:" + std::to_string(lines.at(k)); };
      try {
        crumble::check_placement(p, crumble::Box{-1e-3, 1e-3, -1e-3, 1e-3, !closed}, r);
      } catch (const crumble::ConfigError&) {
      }
    }
  } catch (const crumble::ConfigError&) {
  }
  return 0;
}
