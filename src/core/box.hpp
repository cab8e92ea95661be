#pragma once
// Simulation box: always periodic in x; in y periodic or closed by flat walls.
#include <cmath>

namespace crumble {

struct Box {
  double xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  bool periodic_y = false;

  double lx() const { return xhi - xlo; }
  double ly() const { return yhi - ylo; }
  // Maps a coordinate into [lo, hi).
  static double wrap(double v, double lo, double len) {
    double w = v - len * std::floor((v - lo) / len);
    return w >= lo + len ? w - len : w;
  }
  double wrap_x(double x) const { return wrap(x, xlo, lx()); }
  double wrap_y(double y) const { return periodic_y ? wrap(y, ylo, ly()) : y; }
  // Shift to add to (x_j - x_i) for the nearest periodic image.
  double image_shift_x(double dx) const { return -lx() * std::nearbyint(dx / lx()); }
  double image_shift_y(double dy) const { return periodic_y ? -ly() * std::nearbyint(dy / ly()) : 0.0; }
};

}  // namespace crumble
