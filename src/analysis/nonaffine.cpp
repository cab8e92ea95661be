#include "analysis/nonaffine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include "analysis/bond_order.hpp"
#include "analysis/close_pairs.hpp"

namespace crumble {

namespace {
const double nan = std::numeric_limits<double>::quiet_NaN();

// Sums of one powder's neighbour vectors: X = sum d1 d0^T, Y = sum d0 d0^T.
struct Sums {
  double x[2][2] = {{0, 0}, {0, 0}}, y[2][2] = {{0, 0}, {0, 0}};
  std::size_t n = 0;
  void add(double a0, double b0, double a1, double b1) {
    x[0][0] += a1 * a0, x[0][1] += a1 * b0, x[1][0] += b1 * a0, x[1][1] += b1 * b0;
    y[0][0] += a0 * a0, y[0][1] += a0 * b0, y[1][1] += b0 * b0;
    ++n;
  }
};

double image(double dx, double lx) { return dx - lx * std::nearbyint(dx / lx); }  // minimum image in x

double quantile(std::vector<double> v, double q) {  // linear between order statistics
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(std::floor(h));
  return k + 1 < v.size() ? v[k] + (h - static_cast<double>(k)) * (v[k + 1] - v[k]) : v[k];
}
}  // namespace

double correlation_length(std::span<const double> x, std::span<const double> y, std::span<const double> v,
                          std::span<const std::uint8_t> include, double xlo, double xhi, double bin, double range) {
  const std::size_t n = x.size();
  if (y.size() != n || v.size() != n || include.size() != n)
    throw std::invalid_argument("correlation_length: x, y, v and include need one value per powder");
  std::vector<std::uint8_t> in(n, 0);
  double sum = 0, ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (include[i] && std::isfinite(v[i])) {
      in[i] = 1, sum += v[i], ++m;
      ylo = std::min(ylo, y[i]), yhi = std::max(yhi, y[i]);
    }
  if (m < 2) return nan;
  const double mean = sum / static_cast<double>(m);
  double var = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (in[i]) var += (v[i] - mean) * (v[i] - mean) / static_cast<double>(m);
  range = std::min({range, 0.5 * (xhi - xlo), 0.5 * (yhi - ylo)});
  if (!(var > 0) || range < bin) return nan;
  // The normalised fluctuation as a real "psi": bond_correlation's <Re psi_i conj psi_j>.
  std::vector<std::complex<double>> dv(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (in[i]) dv[i] = (v[i] - mean) / std::sqrt(var);
  const BondCorrelation c = bond_correlation(x, y, dv, in, xlo, xhi, bin, range);
  return decay_length(c.r, c.g);
}

NonaffineDisplacements nonaffine_displacements(const MotionWindow& w) {
  const std::size_t n = w.x0.size();
  NonaffineDisplacements u;
  u.ux.assign(n, nan), u.uy.assign(n, nan);
  const double scale = w.lx1 / w.lx0;
  std::vector<double> dx(n), dy(n);
  double m = 0, sy = 0, sdx = 0, sdy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!w.include[i]) continue;
    dx[i] = image(w.x1[i] - (w.xlo + (w.x0[i] - w.xlo) * scale), w.lx1), dy[i] = w.y1[i] - w.y0[i];
    m += 1, sy += w.y0[i], sdx += dx[i], sdy += dy[i];
  }
  if (m < 2) return u;
  const double ym = sy / m, cx = sdx / m, cy = sdy / m;
  double syy = 0, sxy = 0, syy1 = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (w.include[i]) {
      const double e = w.y0[i] - ym;
      syy += e * e, sxy += e * (dx[i] - cx), syy1 += e * (dy[i] - cy);
    }
  u.gx = syy > 0 ? sxy / syy : 0.0, u.gy = syy > 0 ? syy1 / syy : 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (w.include[i]) {
      const double e = w.y0[i] - ym;
      u.ux[i] = dx[i] - cx - u.gx * e, u.uy[i] = dy[i] - cy - u.gy * e;
    }
  return u;
}

namespace {
// rms, decay length and first zero of C_u(r) of the displacement field, lengths over d.
void displacement_correlation(const MotionWindow& w, double d, double range, NonaffineResult& res) {
  res.u_rms = res.u_corr_length = res.u_zero = nan;
  const NonaffineDisplacements u = nonaffine_displacements(w);
  const std::size_t n = u.ux.size();
  double s2 = 0, m = 0, ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
  for (std::size_t i = 0; i < n; ++i)
    if (w.include[i] && std::isfinite(u.ux[i])) {
      s2 += u.ux[i] * u.ux[i] + u.uy[i] * u.uy[i], m += 1;
      ylo = std::min(ylo, w.y0[i]), yhi = std::max(yhi, w.y0[i]);
    }
  if (m < 2) return;
  res.u_rms = std::sqrt(s2 / m) / d;
  range = std::min({range, 0.5 * w.lx0, 0.5 * (yhi - ylo)});
  if (!(s2 > 0) || range < d) return;
  // u as a complex number: bond_correlation's <Re u_i conj u_j> = <u_i . u_j>.
  const double rms = std::sqrt(s2 / m);
  std::vector<std::complex<double>> z(n, 0.0);
  std::vector<std::uint8_t> in(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (w.include[i] && std::isfinite(u.ux[i])) z[i] = {u.ux[i] / rms, u.uy[i] / rms}, in[i] = 1;
  const BondCorrelation c = bond_correlation(w.x0, w.y0, z, in, w.xlo, w.xlo + w.lx0, d, range);
  res.u_corr_length = decay_length(c.r, c.g) / d;
  res.u_zero = std::numeric_limits<double>::infinity();
  double r_prev = nan, g_prev = nan;
  for (std::size_t k = 0; k < c.r.size(); ++k) {
    if (std::isnan(c.g[k])) continue;
    if (c.g[k] < 0) {
      res.u_zero = (std::isnan(g_prev) ? c.r[k] : r_prev + (c.r[k] - r_prev) * g_prev / (g_prev - c.g[k])) / d;
      break;
    }
    r_prev = c.r[k], g_prev = c.g[k];
  }
}
}  // namespace

NonaffineResult nonaffine_motion(const MotionWindow& w, const NonaffineOptions& o) {
  const std::size_t n = w.x0.size();
  if (w.y0.size() != n || w.x1.size() != n || w.y1.size() != n || w.radius.size() != n || w.include.size() != n)
    throw std::invalid_argument("nonaffine_motion: both states, radius and include need one value per powder");
  if (!(w.lx0 > 0) || !(w.lx1 > 0)) throw std::invalid_argument("nonaffine_motion: the widths must be positive");
  NonaffineResult res;
  res.d2min.assign(n, nan);
  double d = 0;
  for (std::size_t i = 0; i < n; ++i) d += 2.0 * w.radius[i] / static_cast<double>(n);
  if (n == 0 || !(d > 0)) {
    res.mean = res.median = res.p95 = res.rearranging = res.correlation_length = nan;
    res.u_rms = res.u_corr_length = res.u_zero = nan;
    return res;
  }
  displacement_correlation(w, d, o.range * d, res);
  // The neighbours in the reference state; each pair adds to both of its powders.
  const double reach = std::min(o.cutoff * d, 0.5 * w.lx0);
  const auto pairs = close_pairs(w.x0, w.y0, w.xlo, w.xlo + w.lx0, reach);
  auto vectors = [&](std::uint32_t i, std::uint32_t j, double v[4]) {
    v[0] = image(w.x0[j] - w.x0[i], w.lx0), v[1] = w.y0[j] - w.y0[i];
    v[2] = image(w.x1[j] - w.x1[i], w.lx1), v[3] = w.y1[j] - w.y1[i];
  };
  std::vector<Sums> s(n);
  for (const auto& [i, j] : pairs) {
    double v[4];
    vectors(i, j, v);
    if (w.include[i]) s[i].add(v[0], v[1], v[2], v[3]);
    if (w.include[j]) s[j].add(-v[0], -v[1], -v[2], -v[3]);
  }
  // J = X Y^-1 for each powder whose neighbours span the plane (at least 3 of them).
  std::vector<std::array<double, 4>> J(n);
  std::vector<std::uint8_t> ok(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!w.include[i] || s[i].n < 3) continue;
    const auto& Y = s[i].y;
    const double det = Y[0][0] * Y[1][1] - Y[0][1] * Y[0][1], tr = Y[0][0] + Y[1][1];
    if (!(det > 1e-12 * tr * tr)) continue;  // the neighbours lie on a line
    const double inv[2][2] = {{Y[1][1] / det, -Y[0][1] / det}, {-Y[0][1] / det, Y[0][0] / det}};
    const auto& X = s[i].x;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) J[i][2 * r + c] = X[r][0] * inv[0][c] + X[r][1] * inv[1][c];
    ok[i] = 1;
  }
  // The residual: sum over the neighbours of |d1 - J d0|^2.
  std::vector<double> res2(n, 0.0);
  auto residual = [&](std::size_t i, double a0, double b0, double a1, double b1) {
    const double ex = a1 - J[i][0] * a0 - J[i][1] * b0, ey = b1 - J[i][2] * a0 - J[i][3] * b0;
    res2[i] += ex * ex + ey * ey;
  };
  for (const auto& [i, j] : pairs) {
    double v[4];
    vectors(i, j, v);
    if (ok[i]) residual(i, v[0], v[1], v[2], v[3]);
    if (ok[j]) residual(j, -v[0], -v[1], -v[2], -v[3]);
  }
  std::vector<double> measured;
  for (std::size_t i = 0; i < n; ++i)
    if (ok[i]) {
      res.d2min[i] = res2[i] / (static_cast<double>(s[i].n) * d * d);
      measured.push_back(res.d2min[i]);
    }
  res.powders = measured.size();
  if (measured.empty()) {
    res.mean = res.median = res.p95 = res.rearranging = res.correlation_length = nan;
    return res;
  }
  double sum = 0;
  std::size_t above = 0;
  for (const double v : measured) sum += v, above += v > o.threshold ? 1 : 0;
  const double m = static_cast<double>(measured.size());
  res.mean = sum / m;
  res.median = quantile(measured, 0.5);
  res.p95 = quantile(measured, 0.95);
  res.rearranging = static_cast<double>(above) / m;
  // The correlation in the present state's positions, lengths in mean diameters.
  const std::vector<std::uint8_t> has(res.d2min.size(), 1);
  res.correlation_length = correlation_length(w.x1, w.y1, res.d2min, has, w.xlo, w.xlo + w.lx1, d, o.range * d) / d;
  return res;
}

}  // namespace crumble
