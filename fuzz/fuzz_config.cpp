// The TOML case reader: any text is either a ParamSet or a ConfigError, and a parsed set
// survives validation, printing and re-parsing.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/config.hpp"
#include "protocol/validate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    crumble::ParamSet ps = crumble::parse_config(text, "fuzz.toml", "/nonexistent");
    const std::string again = crumble::to_toml(ps);
    crumble::parse_config(again, "resolved.toml", "/nonexistent");  // what a run writes must read back
    // Validation only for grid cases (a particle file would be read from disk), and only
    // small grids (validation builds the sample).
    if (ps.integer("sample.nx") * ps.integer("sample.ny") <= 10000) crumble::validate_case(ps);
  } catch (const crumble::ConfigError&) {
  }
  return 0;
}
