#pragma once
// Non-affine motion between two states of the same powders (beyond the paper; issue 24:
// do the powders move cooperatively or independently?). D2_min of Falk and Langer
// (Phys. Rev. E 57, 7192, 1998): for powder i and its neighbours j (closer than the
// cutoff in the reference state), the relative vectors d_ij before and after the window,
// J the affine map that fits them best (J = X Y^-1, X = sum d1 d0^T, Y = sum d0 d0^T),
// and D2_min the residual sum |d1_ij - J d0_ij|^2, here divided by the number of
// neighbours and the mean diameter squared: the mean squared non-affine displacement of
// a neighbour, in diameters squared.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace crumble {

struct NonaffineOptions {
  double cutoff = 2.5;      // analysis.d2min_cutoff: neighbours within this many mean diameters
  double threshold = 0.01;  // analysis.d2min_threshold: rearranging above this D2_min (diameters^2)
  double range = 20.0;      // analysis.d2min_range: its correlation up to this many mean diameters
};

// Two states of n powders in the same order. Periodic in x with the reference width
// lx0 and the present width lx1 (the minimum image of each relative vector); open in y.
struct MotionWindow {
  std::span<const double> x0, y0, x1, y1, radius;
  std::span<const std::uint8_t> include;  // the powders measured (the free ones); every powder is a neighbour
  double xlo = 0, lx0 = 1, lx1 = 1;
};

struct NonaffineResult {
  std::vector<double> d2min;             // per powder, normalised; NaN where not measured
  std::size_t powders = 0;               // measured: included, with at least 3 neighbours spanning the plane
  double mean = 0, median = 0, p95 = 0;  // of D2_min over the measured powders
  double rearranging = 0;                // share of them above the threshold
  double correlation_length = 0;         // of D2_min, in mean diameters (correlation_length below)
  // The non-affine displacement field (nonaffine_displacements below): its rms in mean
  // diameters, the decay length of its correlation C_u(r) = <u_i . u_j> / <|u|^2> and the
  // first r where C_u < 0 (the size of the cooperatively moving regions), both in mean
  // diameters (+inf: no decay, or no crossing, within the range).
  double u_rms = 0, u_corr_length = 0, u_zero = 0;
};

// D2_min of each included powder. NaN statistics when none is measured. Throws
// std::invalid_argument on inconsistent sizes.
NonaffineResult nonaffine_motion(const MotionWindow& w, const NonaffineOptions& o);

// Each included powder's displacement from state 0 to 1 minus the affine part of the whole
// sample's: the width's change maps x (x0 -> xlo + (x0 - xlo) lx1 / lx0), and a fit of the
// displacements linear in y0 (d = c + g (y0 - mean y0): the only affine field a box periodic
// in x admits besides that) takes the rest. NaN where not included. The same units as x.
struct NonaffineDisplacements {
  std::vector<double> ux, uy;
  double gx = 0, gy = 0;  // the fitted gradients d(dx)/dy (simple shear) and d(dy)/dy
};
NonaffineDisplacements nonaffine_displacements(const MotionWindow& w);

// The correlation length of a scalar field v over the included powders (finite v):
// C(r) = < dv_i dv_j > / < dv^2 >, dv = v - mean, over pairs at minimum-image distance r
// (periodic in x over [xlo, xhi)) in bins one `bin` wide centred on multiples of it, up to
// range (at most half the width and height), fitted by exp(-r / xi) down to C = 0.05 as the
// g_6 decay length is (bond_order.hpp decay_length). In the units of x; NaN with fewer
// than two powders or no spread; +inf when C does not decay over the range.
double correlation_length(std::span<const double> x, std::span<const double> y, std::span<const double> v,
                          std::span<const std::uint8_t> include, double xlo, double xhi, double bin, double range);

}  // namespace crumble
