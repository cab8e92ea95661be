#include "analysis/bond_order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/line_fit.hpp"

namespace crumble {

std::vector<std::complex<double>> bond_order(const Tessellation& t, int n) {
  std::vector<std::complex<double>> psi(t.size(), 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    double total = 0;
    std::complex<double> s = 0;
    for (const CellFace& f : t.faces_of(i)) {
      s += f.length * std::polar(1.0, n * std::atan2(f.ny, f.nx));
      total += f.length;
    }
    if (total > 0) psi[i] = s / total;
  }
  return psi;
}

BondCorrelation bond_correlation(std::span<const double> x, std::span<const double> y,
                                 std::span<const std::complex<double>> psi, std::span<const std::uint8_t> include,
                                 double xlo, double xhi, double bin_width, double range) {
  const std::size_t n = x.size();
  const double lx = xhi - xlo;
  if (y.size() != n || psi.size() != n || include.size() != n)
    throw std::invalid_argument("bond_correlation: x, y, psi, include of different lengths");
  if (!(bin_width > 0) || !(lx > 0) || !(range >= bin_width) || range > 0.5 * lx)
    throw std::invalid_argument("bond_correlation: need bin_width > 0 and bin_width <= range <= half the width");
  const auto bins = static_cast<std::size_t>(std::floor(range / bin_width + 0.5));
  BondCorrelation c;
  c.r.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) c.r[k] = static_cast<double>(k + 1) * bin_width;
  std::vector<double> sum(bins, 0.0);
  c.pairs.assign(bins, 0);
  const double rmax = (static_cast<double>(bins) + 0.5) * bin_width;

  // Cells of side >= rmax: each pair within rmax lies in the same or adjacent cells.
  std::vector<std::size_t> in;
  double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
  for (std::size_t i = 0; i < n; ++i)
    if (include[i]) {
      in.push_back(i);
      ylo = std::min(ylo, y[i]);
      yhi = std::max(yhi, y[i]);
    }
  if (in.size() >= 2) {
    const int cx = std::max(1, static_cast<int>(lx / rmax));
    const int cy = std::max(1, static_cast<int>((yhi - ylo) / rmax));
    const double wx = lx / cx, wy = std::max(yhi - ylo, rmax) / cy;
    std::vector<std::vector<std::size_t>> cell(static_cast<std::size_t>(cx * cy));
    auto col = [&](double v) {
      return std::min(cx - 1, static_cast<int>((v - lx * std::floor((v - xlo) / lx) - xlo) / wx));
    };
    auto row = [&](double v) { return std::min(cy - 1, static_cast<int>((v - ylo) / wy)); };
    for (const std::size_t i : in) cell[static_cast<std::size_t>(row(y[i]) * cx + col(x[i]))].push_back(i);
    for (const std::size_t i : in) {
      const int ci = col(x[i]), ri = row(y[i]);
      int cols[3] = {ci, (ci + cx - 1) % cx, (ci + 1) % cx};
      const int ncol = cx >= 3 ? 3 : cx;  // fewer columns than three: each once
      if (cx == 2) cols[1] = 1 - ci;
      for (int dr = -1; dr <= 1; ++dr) {
        const int r = ri + dr;
        if (r < 0 || r >= cy) continue;
        for (int k = 0; k < ncol; ++k)
          for (const std::size_t j : cell[static_cast<std::size_t>(r * cx + cols[k])]) {
            if (j <= i) continue;
            double dx = x[j] - x[i];
            dx -= lx * std::nearbyint(dx / lx);
            const double dy = y[j] - y[i], d = std::sqrt(dx * dx + dy * dy);
            const double b = std::floor(d / bin_width + 0.5);  // bin k + 1 is centred on (k + 1) w
            if (b < 1 || b > static_cast<double>(bins)) continue;
            const auto k2 = static_cast<std::size_t>(b) - 1;
            sum[k2] += (psi[i] * std::conj(psi[j])).real();
            ++c.pairs[k2];
          }
      }
    }
  }
  c.g.resize(bins);
  for (std::size_t k = 0; k < bins; ++k)
    c.g[k] = c.pairs[k] ? sum[k] / static_cast<double>(c.pairs[k]) : std::numeric_limits<double>::quiet_NaN();
  return c;
}

double decay_length(std::span<const double> r, std::span<const double> g, double g_floor) {
  std::vector<double> xs, ys;
  for (std::size_t k = 0; k < r.size() && k < g.size(); ++k) {
    if (std::isnan(g[k])) {
      if (xs.empty()) continue;  // empty bins before the first pair
      break;
    }
    if (!(g[k] > g_floor)) break;
    xs.push_back(r[k]);
    ys.push_back(std::log(g[k]));
  }
  if (xs.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const LineFit f = fit_line(xs, ys);
  return f.slope < 0 ? -1.0 / f.slope : std::numeric_limits<double>::infinity();
}

OrderResult order_statistics(std::span<const double> x, std::span<const double> y,
                             std::span<const std::complex<double>> psi, std::span<const std::uint8_t> include,
                             double xlo, double xhi, const OrderOptions& o) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  OrderResult res;
  std::complex<double> sum = 0;
  double mag = 0, ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
  std::size_t crystal = 0;
  for (std::size_t i = 0; i < psi.size(); ++i)
    if (include[i]) {
      ++res.powders;
      sum += psi[i];
      mag += std::abs(psi[i]);
      crystal += std::abs(psi[i]) > o.crystal_threshold ? 1 : 0;
      ylo = std::min(ylo, y[i]);
      yhi = std::max(yhi, y[i]);
    }
  if (res.powders == 0) {
    res.global = res.local = res.crystalline_fraction = res.decay_length = nan;
    return res;
  }
  const double m = static_cast<double>(res.powders);
  res.global = std::abs(sum) / m;
  res.local = mag / m;
  res.crystalline_fraction = static_cast<double>(crystal) / m;
  const double range = std::min({o.range, 0.5 * (xhi - xlo), 0.5 * (yhi - ylo)});
  if (range >= o.bin_width) {
    res.correlation = bond_correlation(x, y, psi, include, xlo, xhi, o.bin_width, range);
    res.decay_length = decay_length(res.correlation.r, res.correlation.g);
  } else {
    res.decay_length = nan;
  }
  return res;
}

}  // namespace crumble
