#pragma once
// Rectangular analysis domain [x0, x1] x [y0, y1]: the sample between the walls,
// the box width in x (section 4: periodic in x).
#include <cmath>
#include <stdexcept>
#include <string>

namespace crumble {

struct Domain {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;

  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  double area() const { return width() * height(); }
  // Throws std::invalid_argument unless the bounds are finite with x0 < x1, y0 < y1.
  void validate() const;
};

inline void Domain::validate() const {
  const bool finite = std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1);
  if (!finite || !(x0 < x1) || !(y0 < y1))
    throw std::invalid_argument("domain: needs finite bounds with x0 < x1 and y0 < y1, got [" + std::to_string(x0) +
                                ", " + std::to_string(x1) + "] x [" + std::to_string(y0) + ", " + std::to_string(y1) +
                                "]");
}

}  // namespace crumble
