#include "analysis/rigidity.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "analysis/line_fit.hpp"

namespace crumble {

CoordinationResult coordination_statistics(std::size_t n,
                                           std::span<const std::pair<std::uint32_t, std::uint32_t>> contacts,
                                           std::span<const std::uint8_t> include, bool frictional,
                                           int rattler_contacts) {
  if (include.size() != n) throw std::invalid_argument("coordination_statistics: one include flag per powder");
  std::vector<int> z(n, 0);
  for (const auto& [i, j] : contacts) {
    if (i >= n || j >= n) throw std::invalid_argument("coordination_statistics: a contact index out of range");
    ++z[i], ++z[j];
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CoordinationResult r;
  r.isostatic = isostatic_coordination(frictional);
  double all = 0, backbone = 0;
  std::size_t rattlers = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (include[i]) {
      ++r.powders;
      all += z[i];
      if (z[i] < rattler_contacts)
        ++rattlers;
      else
        backbone += z[i];
    }
  if (r.powders == 0) {
    r.mean = r.backbone = r.excess = r.rattler_fraction = nan;
    return r;
  }
  r.mean = all / static_cast<double>(r.powders);
  r.rattler_fraction = static_cast<double>(rattlers) / static_cast<double>(r.powders);
  r.backbone = rattlers < r.powders ? backbone / static_cast<double>(r.powders - rattlers) : nan;
  r.excess = r.backbone - r.isostatic;
  return r;
}

double SlopeSums::slope() const {
  // Centred sums: the strains are small and close together.
  const double sxx_c = sxx - sx * sx / n, sxy_c = sxy - sx * sy / n;
  return n >= 3 && sxx_c > 0 ? sxy_c / sxx_c : std::numeric_limits<double>::quiet_NaN();
}

ModulusFit initial_modulus(std::span<const double> strain, std::span<const double> stress, double window) {
  if (strain.size() != stress.size()) throw std::invalid_argument("initial_modulus: one stress per strain");
  ModulusFit f;
  f.modulus = f.r2 = std::numeric_limits<double>::quiet_NaN();
  std::size_t k = 0;
  while (k < strain.size() && strain[k] - strain[0] <= window && (k == 0 || strain[k] >= strain[k - 1])) ++k;
  f.points = k;
  if (k < 3 || !(strain[k - 1] > strain[0])) return f;
  const LineFit l = fit_line(strain.first(k), stress.first(k));
  f.modulus = l.slope;
  f.r2 = l.r2;
  return f;
}

}  // namespace crumble
