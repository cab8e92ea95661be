#pragma once
// Every parameter is declared once (parameters.cpp) with name, unit, default, bounds
// and a one-line description. That table drives config parsing, validation,
// `crumble params`, --set, and the resolved config written with every result.
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace crumble {

enum class ParamKind { Real, Integer, Bool, Text, Choice, RealOrAuto, Range };

struct ParamSpec {
  std::string key;      // dotted path, e.g. "material.E"; stage keys are "stage.TYPE.name"
  ParamKind kind;
  std::string unit;     // SI unit or "-" or "%"
  std::string def;      // default as a TOML literal; empty = required (or unset for Text)
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // Choice only
  std::string help;
  bool lo_open = false;  // true: value must be > lo (not >=)
};

using ParamValue = std::variant<double, std::int64_t, bool, std::string, std::array<double, 2>>;

const std::vector<ParamSpec>& parameter_table();
const ParamSpec* find_param(std::string_view key);
// The stage types and their keys (without the "stage.TYPE." prefix).
std::vector<std::string> stage_types();

// A configuration error naming the key (or file and line) and what is allowed.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StageConfig {
  std::string type;
  std::map<std::string, ParamValue> values;  // keys without prefix
  double real(const std::string& k) const;
  std::int64_t integer(const std::string& k) const;
  bool flag(const std::string& k) const;
  std::string text(const std::string& k) const;
  bool is_auto(const std::string& k) const;
};

struct ParamSet {
  std::map<std::string, ParamValue> values;  // global keys, defaults filled in
  std::vector<StageConfig> stages;
  std::string base_dir;                      // directory of the config file (for relative paths)
  std::map<std::string, std::string> origin; // where a global key was set: "FILE:LINE" or "--set KEY"

  double real(const std::string& k) const;
  std::int64_t integer(const std::string& k) const;
  bool flag(const std::string& k) const;
  std::string text(const std::string& k) const;
  std::array<double, 2> range(const std::string& k) const;
  bool is_auto(const std::string& k) const;
  void set(const std::string& k, ParamValue v) { values[k] = std::move(v); }
  // "FILE:LINE: " (or "--set KEY: ") of a key for messages, "" for a default.
  std::string where(const std::string& k) const {
    const auto it = origin.find(k);
    return it == origin.end() ? std::string() : it->second + ": ";
  }
};

// Renders a value as a TOML literal.
std::string to_toml_literal(const ParamValue& v);
// Checks kind and bounds of v for spec s; throws ConfigError mentioning `where`.
ParamValue check_value(const ParamSpec& s, const ParamValue& v, const std::string& where);
// Up to 3 known keys closest to `key` (edit distance), for error messages.
std::vector<std::string> nearest_keys(std::string_view key, const std::vector<std::string>& known);

}  // namespace crumble
