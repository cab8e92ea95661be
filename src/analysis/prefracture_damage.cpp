#include "analysis/prefracture_damage.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "io/crack_map_png.hpp"
#include "io/json.hpp"
#include "neighbor/contact_list.hpp"

namespace crumble {

double PrefractureDamage::damaged_fraction() const {
  return free_powders ? static_cast<double>(damaged_free) / static_cast<double>(free_powders) : 0.0;
}

std::vector<std::pair<std::string, std::string>> PrefractureDamage::json_items() const {
  return {{"prefracture_formed_contacts", json_num(static_cast<std::int64_t>(formed_contacts))},
          {"prefracture_lost_contacts", json_num(static_cast<std::int64_t>(lost_contacts))},
          {"prefracture_damaged_fraction", json_num(damaged_fraction())}};
}

PrefractureDamage prefracture_damage(const Particles& p, const std::vector<std::pair<std::int64_t, std::int64_t>>& formed,
                                     const std::vector<std::pair<std::int64_t, std::int64_t>>& now) {
  std::vector<std::int64_t> slot(p.size(), -1);  // slot of each id
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto id = p.id[i];
    if (id < 0 || static_cast<std::size_t>(id) >= p.size())
      throw std::invalid_argument(fmt::format("prefracture_damage: powder id {} out of range", id));
    slot[static_cast<std::size_t>(id)] = static_cast<std::int64_t>(i);
  }
  auto sorted = [&](const std::vector<std::pair<std::int64_t, std::int64_t>>& v) {
    std::vector<std::pair<std::int64_t, std::int64_t>> s;
    s.reserve(v.size());
    for (const auto& [a, b] : v) {
      if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= p.size() || static_cast<std::size_t>(b) >= p.size())
        throw std::invalid_argument(fmt::format("prefracture_damage: contact ({}, {}) names an unknown id", a, b));
      s.push_back(std::minmax(a, b));
    }
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
    return s;
  };
  const auto f = sorted(formed), n = sorted(now);
  PrefractureDamage d;
  d.damaged.assign(p.size(), 0);
  for (const auto& pr : f) {
    const auto i = static_cast<std::size_t>(slot[pr.first]), j = static_cast<std::size_t>(slot[pr.second]);
    if (skip_pair(p.group[i], p.group[j])) continue;
    ++d.formed_contacts;
    if (std::binary_search(n.begin(), n.end(), pr)) continue;
    ++d.lost_contacts;
    d.damaged[i] = d.damaged[j] = 1;
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.group_of(i) == Group::Free) {
      ++d.free_powders;
      d.damaged_free += d.damaged[i];
    }
  return d;
}

void write_prefracture_map(const std::string& path, const Particles& p, const Box& box, const PrefractureDamage& d,
                           int width_px, const std::string& title) {
  double ylo = 1e300, yhi = -1e300;
  std::vector<double> ax(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    ylo = std::min(ylo, p.y[i] - p.radius[i]);
    yhi = std::max(yhi, p.y[i] + p.radius[i]);
    ax[i] = box.wrap_x(p.x[i]);
  }
  CrackMapOptions mo;
  mo.width_px = width_px;
  mo.title = title;
  mo.periodic_x = true;
  write_crack_map_png(path, ax, p.y, p.radius, d.damaged, Domain{box.xlo, box.xhi, ylo, yhi}, mo);
}

}  // namespace crumble
