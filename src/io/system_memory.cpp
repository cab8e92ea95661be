#include "io/system_memory.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace crumble {

namespace {
// "500M", "2G", "123456": bytes, or nullopt when it is not such a number.
std::optional<double> parse_size(const std::string& s) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (...) {
    return std::nullopt;
  }
  const std::string unit = s.substr(used);
  const double f = unit.empty() ? 1.0 : unit == "K" || unit == "k" ? 1e3 : unit == "M" ? 1e6 : unit == "G" ? 1e9 : -1.0;
  if (f < 0 || !(v >= 0)) return std::nullopt;
  return v * f;
}

std::optional<double> read_number(const char* path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max") return std::nullopt;
  return parse_size(word);
}
}  // namespace

std::optional<AvailableMemory> available_memory() {
  if (const char* env = std::getenv("CRUMBLE_MEMORY_AVAILABLE")) {
    if (const auto v = parse_size(env)) return AvailableMemory{*v, fmt::format("CRUMBLE_MEMORY_AVAILABLE={}", env)};
  }
  std::optional<AvailableMemory> best;
  std::ifstream info("/proc/meminfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream ls(line.substr(13));
    double kb = 0;
    if (ls >> kb) best = AvailableMemory{kb * 1024.0, "MemAvailable of /proc/meminfo"};
  }
  // cgroup v2: the limit of this process's group less what the group uses.
  if (const auto limit = read_number("/sys/fs/cgroup/memory.max")) {
    const double used = read_number("/sys/fs/cgroup/memory.current").value_or(0.0);
    const double left = *limit > used ? *limit - used : 0.0;
    if (!best || left < best->bytes) best = AvailableMemory{left, "the cgroup's memory.max less memory.current"};
  }
  return best;
}

std::string format_bytes(double b) {
  if (b >= 1e12) return fmt::format("{:.1f} TB", b / 1e12);
  if (b >= 1e9) return fmt::format("{:.1f} GB", b / 1e9);
  if (b >= 1e6) return fmt::format("{:.1f} MB", b / 1e6);
  return fmt::format("{:.1f} kB", b / 1e3);
}

}  // namespace crumble
