#pragma once
// A small JSON text builder for summary.json and command output (no parsing).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace crumble {

inline std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) o += fmt::format("\\u{:04x}", int(c));
        else o += c;
    }
  }
  return o + "\"";
}
inline std::string json_num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }
inline std::string json_num(std::int64_t v) { return fmt::format("{}", v); }
template <class T>
std::string json_array(const std::vector<T>& v) {
  std::string o = "[";
  for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + json_num(v[i]);
  return o + "]";
}

// Builds {"k": v, ...} in insertion order; values are JSON text.
class JsonObject {
 public:
  JsonObject& raw(const std::string& k, const std::string& json) {
    items_.push_back(json_str(k) + ": " + json);
    return *this;
  }
  JsonObject& num(const std::string& k, double v) { return raw(k, json_num(v)); }
  JsonObject& integer(const std::string& k, std::int64_t v) { return raw(k, json_num(v)); }
  JsonObject& str(const std::string& k, const std::string& v) { return raw(k, json_str(v)); }
  JsonObject& boolean(const std::string& k, bool v) { return raw(k, v ? "true" : "false"); }
  std::string text(int indent = 0) const {
    if (items_.empty()) return "{}";
    const std::string pad(indent, ' '), sep = indent ? ",\n" : ", ";
    std::string o = indent ? "{\n" : "{";
    for (std::size_t i = 0; i < items_.size(); ++i) o += (i ? sep : "") + pad + items_[i];
    return o + (indent ? "\n}" : "}");
  }

 private:
  std::vector<std::string> items_;
};

}  // namespace crumble
