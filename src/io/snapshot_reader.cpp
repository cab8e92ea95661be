#include "io/snapshot_reader.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace crumble {

namespace fs = std::filesystem;

namespace {
std::string attribute(const std::string& line, const std::string& name) {
  const std::string key = name + "=\"";
  const auto a = line.find(key);
  if (a == std::string::npos) return {};
  const auto b = line.find('"', a + key.size());
  return b == std::string::npos ? std::string() : line.substr(a + key.size(), b - a - key.size());
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read '{}'", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

std::vector<SnapshotEntry> read_snapshot_list(const std::string& run_dir) {
  const auto pvd = fs::path(run_dir) / "snapshots.pvd";
  if (!fs::exists(pvd))
    throw std::runtime_error(fmt::format("{}: no snapshots.pvd (not a run directory, or no snapshot written yet)",
                                         run_dir));
  std::istringstream in(slurp(pvd.string()));
  std::vector<SnapshotEntry> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("<DataSet") == std::string::npos) continue;
    SnapshotEntry e;
    const std::string t = attribute(line, "timestep");
    e.vtu = attribute(line, "file");
    char* end = nullptr;
    e.time = std::strtod(t.c_str(), &end);
    if (t.empty() || e.vtu.size() < 5 || end != t.c_str() + t.size())
      throw std::runtime_error(fmt::format("{}: malformed DataSet line: {}", pvd.string(), line));
    e.dump = e.vtu.substr(0, e.vtu.size() - 4) + ".dump";
    const std::string stem = fs::path(e.vtu).stem().string();
    e.tag = stem.substr(0, stem.rfind('_'));
    out.push_back(std::move(e));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  return out;
}

const std::vector<double>& DumpFrame::column(const std::string& name) const {
  const auto it = columns.find(name);
  if (it == columns.end()) throw std::runtime_error(fmt::format("{}: no column '{}' in the dump", path, name));
  return it->second;
}

DumpFrame read_lammps_dump(const std::string& path, bool header_only) {
  const std::string text = slurp(path);
  DumpFrame f;
  f.path = path;
  const char* p = text.c_str();
  const char* end = p + text.size();
  auto bad = [&](const std::string& what) { return std::runtime_error(fmt::format("{}: {}", path, what)); };
  auto next_line = [&]() {
    const char* a = p;
    while (p < end && *p != '\n') ++p;
    std::string s(a, p);
    if (p < end) ++p;
    return s;
  };
  auto number = [&](const char* what) {
    char* e = nullptr;
    const double v = std::strtod(p, &e);
    if (e == p) throw bad(fmt::format("expected a number ({})", what));
    p = e;
    return v;
  };
  std::size_t n = 0;
  std::vector<std::string> names;
  while (p < end) {
    const std::string item = next_line();
    if (item.rfind("ITEM: TIMESTEP", 0) == 0) {
      f.step = static_cast<std::int64_t>(number("timestep"));
      next_line();
    } else if (item.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      n = static_cast<std::size_t>(number("number of atoms"));
      next_line();
    } else if (item.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      f.xlo = number("xlo"), f.xhi = number("xhi");
      f.ylo = number("ylo"), f.yhi = number("yhi");
      number("zlo"), number("zhi");
      next_line();
    } else if (item.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream ss(item.substr(11));
      for (std::string w; ss >> w;) names.push_back(w);
      break;
    } else if (!item.empty()) {
      throw bad("unexpected line '" + item + "'");
    }
  }
  if (names.empty()) throw bad("no ITEM: ATOMS section");
  if (header_only) return f;
  std::vector<std::vector<double>> cols(names.size(), std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (auto& c : cols) c[i] = number("atom value; file cut short?");
  for (std::size_t k = 0; k < names.size(); ++k) f.columns[names[k]] = std::move(cols[k]);
  return f;
}

}  // namespace crumble
