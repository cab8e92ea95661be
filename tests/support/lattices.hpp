#pragma once
// Test lattices in a strip periodic in x: points, the strip's bounds (the lowest and
// highest disc edge, as the packing measures take them) and the pitch.
#include <cmath>
#include <numbers>
#include <vector>

namespace crumble::test {

struct Lattice {
  std::vector<double> x, y, r;
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;
  void add(double px, double py, double pr) { x.push_back(px), y.push_back(py), r.push_back(pr); }
  void bound() {
    ylo = 1e300, yhi = -1e300;
    for (std::size_t i = 0; i < x.size(); ++i) ylo = std::min(ylo, y[i] - r[i]), yhi = std::max(yhi, y[i] + r[i]);
  }
};

// nx x ny hexagonal lattice of pitch p, rows along x (odd rows shifted by p / 2),
// discs of radius a, x0 the offset of the first column.
inline Lattice hexagonal(int nx, int ny, double p, double a, double x0 = 0.0, double y0 = 0.0) {
  Lattice l;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) l.add(x0 + p * i + 0.5 * p * (j % 2), y0 + std::sqrt(3.0) / 2 * p * j, a);
  l.xlo = 0, l.xhi = nx * p;
  l.bound();
  return l;
}

inline Lattice square(int nx, int ny, double p, double a) {
  Lattice l;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) l.add(p * (i + 0.5), p * j, a);
  l.xlo = 0, l.xhi = nx * p;
  l.bound();
  return l;
}

// The hexagonal lattice of pitch p turned by -beta, beta the angle of its vector
// 2 a1 + a2 (length sqrt(7) p), which so lies along x: periodic with width m sqrt(7) p.
// Points with 0 <= y < height.
inline Lattice turned_hexagonal(int m, double p, double a, double height, double* beta) {
  const double vx = 2.5 * p, vy = std::sqrt(3.0) / 2 * p, b = std::atan2(vy, vx);
  const double w = m * std::sqrt(7.0) * p, c = std::cos(-b), s = std::sin(-b);
  Lattice l;
  const int span = static_cast<int>((w + height) / p) + 4;
  for (int j = -2 * span; j <= 2 * span; ++j)
    for (int i = -2 * span; i <= 2 * span; ++i) {
      const double px = p * (i + 0.5 * j), py = std::sqrt(3.0) / 2 * p * j;
      const double qx = c * px - s * py, qy = s * px + c * py;
      if (qx >= -1e-9 * p && qx < w - 1e-9 * p && qy >= -1e-9 * p && qy < height) l.add(qx, qy, a);
    }
  l.xlo = 0, l.xhi = w;
  l.bound();
  *beta = b;
  return l;
}

}  // namespace crumble::test
