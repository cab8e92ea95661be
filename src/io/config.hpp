#pragma once
// TOML config <-> ParamSet, validated against the parameter table.
#include <string>
#include <vector>

#include "core/parameters.hpp"

namespace crumble {

// Reads and validates a config file; defaults filled in. Throws ConfigError.
ParamSet load_config(const std::string& path);
// Same, from TOML text (base_dir for relative paths).
ParamSet parse_config(const std::string& text, const std::string& source_name, const std::string& base_dir);
// Applies one "key=value" override (value in TOML syntax; bare words are strings).
// "stage.TYPE.key=v" sets the key in every stage of that type.
void apply_override(ParamSet& ps, const std::string& assignment);
// The resolved set as TOML, each key commented with unit and description.
std::string to_toml(const ParamSet& ps);
// `crumble params`: one line per parameter.
std::string parameter_help();

}  // namespace crumble
