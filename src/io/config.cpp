#include "io/config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace crumble {

namespace {

std::vector<std::string> known_keys(const std::string& prefix) {
  std::vector<std::string> k;
  for (const auto& s : parameter_table())
    if (s.key.rfind(prefix, 0) == 0) k.push_back(s.key.substr(prefix.size()));
  return k;
}

std::string unknown_key_message(const std::string& where, const std::string& key, const std::string& prefix) {
  const auto near = nearest_keys(key, known_keys(prefix));
  return fmt::format("{}: unknown key '{}'; nearest valid: {}", where, prefix + key,
                     fmt::join(near.begin(), near.end(), ", "));
}

ParamValue from_node(const toml::node& n, const std::string& where, const std::string& key) {
  if (auto v = n.as_floating_point()) return v->get();
  if (auto v = n.as_integer()) return v->get();
  if (auto v = n.as_boolean()) return v->get();
  if (auto v = n.as_string()) return v->get();
  if (auto a = n.as_array()) {
    if (a->size() == 2) {
      std::array<double, 2> r{};
      for (std::size_t i = 0; i < 2; ++i) {
        const auto& e = *a->get(i);
        if (auto f = e.as_floating_point()) r[i] = f->get();
        else if (auto g = e.as_integer()) r[i] = static_cast<double>(g->get());
        else throw ConfigError(fmt::format("{}: '{}' must hold two numbers", where, key));
      }
      return r;
    }
  }
  throw ConfigError(fmt::format("{}: '{}' has a value of an unsupported type", where, key));
}

ParamValue default_of(const ParamSpec& s) {
  // Checked like a user's value: an integer literal for a real parameter becomes a number,
  // a default outside its own bounds is an error here rather than a surprise later.
  const auto t = toml::parse("v = " + s.def);
  return check_value(s, from_node(*t.get("v"), "built-in default", s.key), "built-in default");
}

std::string line_of(const toml::node& n, const std::string& src) {
  return fmt::format("{}:{}", src, n.source().begin.line);
}

void fill_stage_defaults(StageConfig& st, const std::string& where) {
  const std::string prefix = "stage." + st.type + ".";
  for (const auto& s : parameter_table()) {
    if (s.key.rfind(prefix, 0) != 0) continue;
    const std::string k = s.key.substr(prefix.size());
    if (st.values.count(k)) continue;
    if (s.def.empty()) throw ConfigError(fmt::format("{}: stage '{}' needs '{}' ({}, {})", where, st.type, k, s.help, s.unit));
    st.values[k] = default_of(s);
  }
}

}  // namespace

ParamSet parse_config(const std::string& text, const std::string& src, const std::string& base_dir) {
  toml::table root;
  try {
    root = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: {}", src, e.source().begin.line, e.source().begin.column,
                                  e.description()));
  }
  ParamSet ps;
  ps.base_dir = base_dir;
  for (const auto& s : parameter_table())
    if (s.key.rfind("stage.", 0) != 0 && !s.def.empty()) ps.values[s.key] = default_of(s);

  for (auto&& [tk, tnode] : root) {
    const std::string table(tk.str());
    if (table == "stage") {
      const auto* arr = tnode.as_array();
      if (!arr) throw ConfigError(fmt::format("{}: 'stage' must be an array of tables: [[stage]]", line_of(tnode, src)));
      for (const auto& el : *arr) {
        const auto* st = el.as_table();
        if (!st) throw ConfigError(fmt::format("{}: each [[stage]] must be a table", line_of(el, src)));
        StageConfig sc;
        const auto* type = st->get("type");
        const auto types = stage_types();
        if (!type || !type->as_string())
          throw ConfigError(fmt::format("{}: [[stage]] needs type = one of: {}", line_of(el, src), fmt::join(types, ", ")));
        sc.type = type->as_string()->get();
        if (std::find(types.begin(), types.end(), sc.type) == types.end())
          throw ConfigError(fmt::format("{}: unknown stage type '{}'; allowed: {}", line_of(*type, src), sc.type,
                                        fmt::join(types, ", ")));
        for (auto&& [k, v] : *st) {
          const std::string key(k.str());
          if (key == "type") continue;
          const std::string full = "stage." + sc.type + "." + key;
          const ParamSpec* spec = find_param(full);
          if (!spec) throw ConfigError(unknown_key_message(line_of(v, src), key, "stage." + sc.type + "."));
          sc.values[key] = check_value(*spec, from_node(v, line_of(v, src), full), line_of(v, src));
        }
        fill_stage_defaults(sc, line_of(el, src));
        ps.stages.push_back(std::move(sc));
      }
      continue;
    }
    const auto* tbl = tnode.as_table();
    if (!tbl) {
      throw ConfigError(unknown_key_message(line_of(tnode, src), table, ""));
    }
    for (auto&& [k, v] : *tbl) {
      const std::string full = table + "." + std::string(k.str());
      const ParamSpec* spec = find_param(full);
      if (!spec || full.rfind("stage.", 0) == 0) throw ConfigError(unknown_key_message(line_of(v, src), full, ""));
      ps.values[full] = check_value(*spec, from_node(v, line_of(v, src), full), line_of(v, src));
      ps.origin[full] = line_of(v, src);
    }
  }
  if (!root.contains("stage")) {
    // No [[stage]]: the paper's experiment, each stage with its defaults (examples/paper.toml).
    for (const char* type : {"compress", "relax", "fracture"}) {
      StageConfig sc;
      sc.type = type;
      fill_stage_defaults(sc, src);
      ps.stages.push_back(std::move(sc));
    }
  }
  return ps;
}

ParamSet load_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("cannot read config file '{}'", path));
  std::stringstream ss;
  ss << in.rdbuf();
  const auto base = std::filesystem::absolute(std::filesystem::path(path)).parent_path().string();
  return parse_config(ss.str(), path, base);
}

void apply_override(ParamSet& ps, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(fmt::format("--set '{}': expected key=value", assignment));
  std::string key = assignment.substr(0, eq), val = assignment.substr(eq + 1);
  ParamValue v;
  try {
    const auto t = toml::parse("v = " + val);
    v = from_node(*t.get("v"), "--set", key);
  } catch (const toml::parse_error&) {
    v = val;  // bare word: a string
  }
  const std::string where = "--set " + key;
  const ParamSpec* spec = find_param(key);
  if (!spec) {
    std::vector<std::string> all;
    for (const auto& s : parameter_table()) all.push_back(s.key);
    throw ConfigError(fmt::format("{}: unknown key '{}'; nearest valid: {}", where, key, fmt::join(nearest_keys(key, all), ", ")));
  }
  if (key.rfind("stage.", 0) == 0) {
    const auto rest = key.substr(6);
    const auto type = rest.substr(0, rest.find('.'));
    const auto name = rest.substr(rest.find('.') + 1);
    bool any = false;
    for (auto& st : ps.stages)
      if (st.type == type) {
        st.values[name] = check_value(*spec, v, where);
        any = true;
      }
    if (!any) throw ConfigError(fmt::format("{}: the config has no stage of type '{}'", where, type));
    return;
  }
  ps.values[key] = check_value(*spec, v, where);
  ps.origin[key] = where;
}

std::string to_toml(const ParamSet& ps) {
  std::string out = "# crumble resolved configuration: every parameter, defaults included.\n";
  std::string current;
  for (const auto& s : parameter_table()) {
    if (s.key.rfind("stage.", 0) == 0) continue;
    const auto it = ps.values.find(s.key);
    if (it == ps.values.end()) continue;
    const auto dot = s.key.find('.');
    const std::string table = s.key.substr(0, dot);
    if (table != current) {
      out += fmt::format("\n[{}]\n", table);
      current = table;
    }
    out += fmt::format("{} = {}  # [{}] {}\n", s.key.substr(dot + 1), to_toml_literal(it->second), s.unit, s.help);
  }
  for (const auto& st : ps.stages) {
    out += fmt::format("\n[[stage]]\ntype = \"{}\"\n", st.type);
    for (const auto& s : parameter_table()) {
      const std::string prefix = "stage." + st.type + ".";
      if (s.key.rfind(prefix, 0) != 0) continue;
      const auto name = s.key.substr(prefix.size());
      const auto it = st.values.find(name);
      if (it != st.values.end())
        out += fmt::format("{} = {}  # [{}] {}\n", name, to_toml_literal(it->second), s.unit, s.help);
    }
  }
  return out;
}

std::string parameter_help() {
  std::string out = fmt::format("{:<34} {:<8} {:<16} {:<22} {}\n", "key", "unit", "default", "allowed", "description");
  for (const auto& s : parameter_table()) {
    std::string allowed;
    switch (s.kind) {
      case ParamKind::Real:
      case ParamKind::Integer:
      case ParamKind::RealOrAuto:
        allowed = fmt::format("{}{:g}, {:g}]", s.lo_open ? "(" : "[", s.lo, s.hi);
        if (s.kind == ParamKind::RealOrAuto) allowed += " or auto";
        if (s.kind == ParamKind::Integer) allowed += " int";
        break;
      case ParamKind::Bool: allowed = "true/false"; break;
      case ParamKind::Text: allowed = "string"; break;
      case ParamKind::Choice: allowed = fmt::format("{}", fmt::join(s.choices, "|")); break;
      case ParamKind::Range: allowed = "[lo, hi]"; break;
    }
    out += fmt::format("{:<34} {:<8} {:<16} {:<22} {}\n", s.key, s.unit, s.def.empty() ? "(required)" : s.def, allowed, s.help);
  }
  return out;
}

}  // namespace crumble
