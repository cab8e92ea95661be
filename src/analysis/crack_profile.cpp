#include "analysis/crack_profile.hpp"

#include <algorithm>
#include <stdexcept>

namespace crumble {

std::vector<double> crack_height_profile(std::span<const double> y, std::span<const std::uint8_t> kept,
                                         std::size_t bands) {
  if (y.size() != kept.size()) throw std::invalid_argument("crack_height_profile: y and kept differ in size");
  if (bands < 1) throw std::invalid_argument("crack_height_profile: needs at least 1 band");
  if (y.empty()) return {};
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  const double y0 = *lo, h = *hi - *lo;
  std::vector<double> share(bands, 0.0);
  std::size_t n = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!kept[i]) continue;
    const double u = h > 0 ? (y[i] - y0) / h : 0.0;
    share[std::min(bands - 1, static_cast<std::size_t>(u * static_cast<double>(bands)))] += 1.0;
    ++n;
  }
  if (n == 0) return {};
  for (double& s : share) s /= static_cast<double>(n);
  return share;
}

}  // namespace crumble
