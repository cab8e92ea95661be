#pragma once
// Bond-orientational order (beyond the paper; issue 24): psi_n of each powder over its
// tessellation neighbours, its global and mean local magnitude, the crystalline share
// and the decay length of the spatial correlation g_6(r).
#include <complex>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/tessellation.hpp"

namespace crumble {

// psi_n,i = sum_f (l_f / L_i) exp(i n theta_f) over the faces f of powder i's cell, theta_f
// the bond angle (the face normal's), l_f the face length, L_i the cell perimeter shared
// with other powders: the face-length weights make psi_n continuous in the positions
// (a vanishing face adds nothing; Mickel et al., J. Chem. Phys. 138, 044501, 2013).
// 0 for a powder without faces. n = 6: 1 in a perfect hexagonal crystal, 0 in a square one.
std::vector<std::complex<double>> bond_order(const Tessellation& t, int n = 6);

// g_6(r) = < Re psi_i conj(psi_j) > over the pairs i < j of the included powders at
// minimum-image distance r (periodic in x) in bins [(k - 1/2) w, (k + 1/2) w), k = 1 .. K,
// r_k = k w, up to range (<= half the width, so the image is unique).
struct BondCorrelation {
  std::vector<double> r, g;        // bin centres and g_6 per bin (NaN in an empty bin)
  std::vector<std::size_t> pairs;  // pairs per bin
};
BondCorrelation bond_correlation(std::span<const double> x, std::span<const double> y,
                                 std::span<const std::complex<double>> psi, std::span<const std::uint8_t> include,
                                 double xlo, double xhi, double bin_width, double range);

// The decay length xi of g(r) ~ exp(-r / xi): least squares of ln g on r over the
// bins from the first non-empty one up to the last before g first falls to g_floor
// (its noise). +inf when g does not decay there (slope >= 0: order over the whole
// range), NaN with fewer than two such bins.
double decay_length(std::span<const double> r, std::span<const double> g, double g_floor = 0.05);

struct OrderOptions {
  double crystal_threshold = 0.7;  // analysis.crystal_psi6: crystalline when |psi_6| above it
  double bin_width = 1.0;          // g_6 bins (the registry uses one mean diameter)
  double range = 20.0;             // g_6 up to this distance (capped at half the width and height)
};

struct OrderResult {
  std::size_t powders = 0;          // included powders
  double global = 0;                // | mean psi_6 |
  double local = 0;                 // mean | psi_6 |
  double crystalline_fraction = 0;  // share with | psi_6 | > crystal_threshold
  double decay_length = 0;          // of g_6, in the units of x (see decay_length)
  BondCorrelation correlation;
};

// Statistics of psi over the included powders (include[i] != 0). NaN throughout when
// none is included.
OrderResult order_statistics(std::span<const double> x, std::span<const double> y,
                             std::span<const std::complex<double>> psi, std::span<const std::uint8_t> include,
                             double xlo, double xhi, const OrderOptions& o);

}  // namespace crumble
