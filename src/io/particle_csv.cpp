#include "io/particle_csv.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "core/parameters.hpp"

namespace crumble {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) {
    const auto b = f.find_first_not_of(" \t\r"), e = f.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : f.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

Particles read_particle_csv(const std::string& path, double rho, std::vector<std::size_t>* lines) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("particle file '{}' cannot be opened: {}", path, std::strerror(errno)));
  return parse_particle_csv(in, path, rho, lines);
}

Particles parse_particle_csv(std::istream& in, const std::string& path, double rho, std::vector<std::size_t>* lines) {
  if (lines) lines->clear();
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(fmt::format("{}:1: particle file is empty", path));
  const auto header = split(line);
  const std::array<std::string, 6> need = {"x", "y", "radius", "vx", "vy", "omega"};
  std::array<int, 6> col{};
  int gcol = -1;
  for (std::size_t k = 0; k < need.size(); ++k) {
    col[k] = -1;
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == need[k]) col[k] = static_cast<int>(c);
    if (col[k] < 0)
      throw ConfigError(fmt::format("{}:1: header lacks column '{}' (need x,y,radius,vx,vy,omega[,group])", path, need[k]));
  }
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == "group") gcol = static_cast<int>(c);
  Particles p;
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto f = split(line);
    if (f.size() != header.size())
      throw ConfigError(fmt::format("{}:{}: {} fields, header has {}", path, lineno, f.size(), header.size()));
    std::array<double, 6> v{};
    for (std::size_t k = 0; k < need.size(); ++k) {
      const std::string& s = f[col[k]];
      std::size_t used = 0;
      try {
        v[k] = std::stod(s, &used);
      } catch (...) {
        used = 0;
      }
      if (used != s.size() || s.empty() || !std::isfinite(v[k]))
        throw ConfigError(fmt::format("{}:{}: column '{}' = '{}' is not a finite number", path, lineno, need[k], s));
    }
    if (v[2] <= 0.0) throw ConfigError(fmt::format("{}:{}: radius {} must be > 0", path, lineno, v[2]));
    Group g = Group::Free;
    if (gcol >= 0) {
      const std::string& s = f[gcol];
      if (s == "0" || s == "free") g = Group::Free;
      else if (s == "1" || s == "fixed") g = Group::Fixed;
      else if (s == "2" || s == "rigid") g = Group::Rigid;
      else throw ConfigError(fmt::format("{}:{}: group '{}' must be 0/free, 1/fixed or 2/rigid", path, lineno, s));
    }
    p.add(v[0], v[1], v[2], v[3], v[4], v[5], g, rho, static_cast<std::int64_t>(p.size()));
    if (lines) lines->push_back(lineno);
  }
  if (p.size() == 0) throw ConfigError(fmt::format("{}: no particles after the header", path));
  return p;
}

}  // namespace crumble
