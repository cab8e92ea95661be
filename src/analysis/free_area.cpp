#include "analysis/free_area.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace crumble {

double free_area_fraction(std::span<const double> radius, double area) {
  if (!(area > 0) || !std::isfinite(area)) throw std::invalid_argument("free_area_fraction: area V must be > 0");
  double covered = 0;
  for (std::size_t i = 0; i < radius.size(); ++i) {
    if (!(radius[i] >= 0) || !std::isfinite(radius[i]))
      throw std::invalid_argument("free_area_fraction: radius " + std::to_string(i) + " must be finite and >= 0");
    covered += radius[i] * radius[i];
  }
  return (area - std::numbers::pi * covered) / area;  // eq. (4)
}

std::vector<int> coordination_numbers(std::size_t n, std::span<const ContactPair> contacts) {
  std::vector<std::pair<std::int64_t, std::int64_t>> e;
  e.reserve(contacts.size());
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const auto [a, b] = contacts[k];
    if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= n || static_cast<std::size_t>(b) >= n)
      throw std::invalid_argument("coordination_numbers: contact " + std::to_string(k) + " names a powder outside [0, " +
                                  std::to_string(n) + ")");
    if (a == b) throw std::invalid_argument("coordination_numbers: contact " + std::to_string(k) + " is a self-contact");
    e.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  std::vector<int> z(n, 0);
  for (const auto& [a, b] : e) ++z[a], ++z[b];
  return z;
}

double mean_coordination(std::size_t n, std::span<const ContactPair> contacts) {
  if (n == 0) throw std::invalid_argument("mean_coordination: no powders");
  const std::vector<int> z = coordination_numbers(n, contacts);
  long long sum = 0;
  for (int v : z) sum += v;
  return static_cast<double>(sum) / static_cast<double>(n);
}

}  // namespace crumble
