#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "analysis/box_count.hpp"
#include "app/analysis_commands.hpp"

namespace crumble {

namespace {

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(trim(f));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// Whole-string finite number, or nothing.
bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  std::size_t used = 0;
  try {
    v = std::stod(s, &used);
  } catch (...) {
    return false;
  }
  return used == s.size() && std::isfinite(v);
}

struct PointFile {
  std::vector<double> x, y, r;  // r empty: bare points
  std::vector<std::size_t> line;  // file line of each point
};

PointFile read_points(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInput(fmt::format("points file '{}' cannot be opened", path));
  std::string line;
  if (!std::getline(in, line)) throw BadInput(fmt::format("{}:1: file is empty (need a header x,y[,radius])", path));
  const auto header = split(line);
  int cx = -1, cy = -1, cr = -1;
  for (std::size_t c = 0; c < header.size(); ++c) {
    int* slot = header[c] == "x" ? &cx : header[c] == "y" ? &cy : header[c] == "radius" ? &cr : nullptr;
    if (!slot) continue;
    if (*slot >= 0) throw BadInput(fmt::format("{}:1: column '{}' appears twice", path, header[c]));
    *slot = static_cast<int>(c);
  }
  if (cx < 0 || cy < 0) throw BadInput(fmt::format("{}:1: header needs columns x and y (optional radius), got '{}'", path, trim(line)));
  PointFile p;
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (trim(line).empty()) continue;
    const auto f = split(line);
    if (f.size() != header.size())
      throw BadInput(fmt::format("{}:{}: {} fields, header has {}", path, lineno, f.size(), header.size()));
    double v[3] = {0, 0, 0};
    const int cols[3] = {cx, cy, cr};
    const char* names[3] = {"x", "y", "radius"};
    for (int k = 0; k < 3; ++k) {
      if (cols[k] < 0) continue;
      if (!parse_number(f[cols[k]], v[k]))
        throw BadInput(fmt::format("{}:{}: column '{}' = '{}' is not a finite number", path, lineno, names[k], f[cols[k]]));
    }
    if (cr >= 0 && !(v[2] > 0)) throw BadInput(fmt::format("{}:{}: radius {} must be > 0", path, lineno, v[2]));
    p.x.push_back(v[0]), p.y.push_back(v[1]);
    if (cr >= 0) p.r.push_back(v[2]);
    p.line.push_back(lineno);
  }
  if (p.x.empty()) throw BadInput(fmt::format("{}: no points after the header", path));
  return p;
}

Domain parse_domain(const std::string& s) {
  const auto f = split(s);
  double v[4];
  if (f.size() != 4) throw BadInput(fmt::format("--domain '{}': need four numbers x0,x1,y0,y1", s));
  for (int k = 0; k < 4; ++k)
    if (!parse_number(f[k], v[k])) throw BadInput(fmt::format("--domain '{}': '{}' is not a finite number", s, f[k]));
  const Domain d{v[0], v[1], v[2], v[3]};
  if (!(d.x0 < d.x1) || !(d.y0 < d.y1)) throw BadInput(fmt::format("--domain '{}': need x0 < x1 and y0 < y1", s));
  return d;
}

// Bounding box of the points, or of the discs; a zero extent becomes a square.
Domain bounding_box(const PointFile& p) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Domain d{inf, -inf, inf, -inf};
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const double r = p.r.empty() ? 0.0 : p.r[i];
    d.x0 = std::min(d.x0, p.x[i] - r), d.x1 = std::max(d.x1, p.x[i] + r);
    d.y0 = std::min(d.y0, p.y[i] - r), d.y1 = std::max(d.y1, p.y[i] + r);
  }
  const double w = d.width(), h = d.height();
  if (w <= 0 && h <= 0) throw BadInput("all points coincide: no extent to box-count over (give --domain)");
  if (w <= 0) d.x0 -= 0.5 * h, d.x1 += 0.5 * h;
  if (h <= 0) d.y0 -= 0.5 * w, d.y1 += 0.5 * w;
  return d;
}

// Centres must lie in the domain (in y, and in x unless periodic).
void check_inside(const std::string& path, const PointFile& p, const Domain& d, bool periodic_x) {
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    const bool out_x = !periodic_x && (p.x[i] < d.x0 || p.x[i] > d.x1);
    if (out_x || p.y[i] < d.y0 || p.y[i] > d.y1)
      throw BadInput(fmt::format("{}:{}: point ({}, {}) lies outside the domain [{}, {}] x [{}, {}]", path, p.line[i],
                                 p.x[i], p.y[i], d.x0, d.x1, d.y0, d.y1));
  }
}

std::string num(double v) { return fmt::format("{:.10g}", v); }

}  // namespace

int boxcount_command(const std::string& csv, const std::string& domain, bool periodic_x) {
  try {
    const PointFile p = read_points(csv);
    const Domain d = domain.empty() ? bounding_box(p) : parse_domain(domain);
    check_inside(csv, p, d, periodic_x);
    if (domain.empty() && periodic_x)
      fmt::print(stderr, "warning: --periodic-x without --domain wraps at the bounding box; give the box width\n");
    BoxCountOptions o;
    o.periodic_x = periodic_x;
    const BoxCountResult r = box_count(p.x, p.y, p.r, d, o);
    std::vector<std::string> sizes;
    for (double s : r.sizes) sizes.push_back(num(s));
    fmt::print(
        "{{\"fractal_dimension\": {}, \"r2\": {}, \"box_sizes\": [{}], \"counts\": [{}], \"columns\": [{}], "
        "\"centre_counts\": [{}], \"fit_window\": {{\"first\": {}, \"last\": {}, \"min_size\": {}, \"max_size\": {}, "
        "\"relaxed\": {}, \"extent\": {}}}, \"min_size\": {}, "
        "\"points\": {}, \"discs\": {}, \"domain\": [{}, {}, {}, {}], \"periodic_x\": {}}}\n",
        num(r.fractal_dimension), num(r.r2), fmt::join(sizes, ", "), fmt::join(r.counts, ", "),
        fmt::join(r.columns, ", "), fmt::join(r.centre_counts, ", "), r.fit_first, r.fit_last,
        num(r.sizes[r.fit_first]), num(r.sizes[r.fit_last]), r.window_relaxed ? "true" : "false", num(r.extent),
        num(r.min_size), p.x.size(), p.r.empty() ? "false" : "true", num(d.x0), num(d.x1), num(d.y0), num(d.y1),
        periodic_x ? "true" : "false");
    return 0;
  } catch (const BadInput& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}: {}\n", csv, e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}

}  // namespace crumble
