#include "core/host.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace crumble {

std::string HostCpu::label() const {
  if (family < 0) return name;
  return fmt::format("{} (family {} model {})", name, family, model);
}

HostCpu parse_cpuinfo(const std::string& text) {
  HostCpu c;
  c.name = "unknown";
  std::istringstream in(text);
  std::string line;
  bool first = true;  // the first processor's block only, but every "processor" counted
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    auto key = line.substr(0, colon);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
    auto value = line.substr(colon + 1);
    if (!value.empty() && value.front() == ' ') value.erase(0, 1);
    if (key == "processor") {
      first = c.cores == 0;
      ++c.cores;
      continue;
    }
    if (!first) continue;
    try {
      if (key == "model name") c.name = value;
      else if (key == "vendor_id") c.vendor = value;
      else if (key == "cpu family") c.family = std::stoi(value);
      else if (key == "model") c.model = std::stoi(value);
    } catch (const std::exception&) {
      // a field that is not a number (another architecture's cpuinfo): left unknown
    }
  }
  return c;
}

const HostCpu& host_cpu() {
  static const HostCpu c = [] {
    std::ifstream f("/proc/cpuinfo");
    std::stringstream s;
    s << f.rdbuf();
    return parse_cpuinfo(s.str());
  }();
  return c;
}

}  // namespace crumble
