#pragma once
// PNG crack map like the paper's Fig. 3: every powder a pale grey disc, crack
// powders black, the domain periodic in x (a disc crossing x0 / x1 is drawn on
// both sides). y points up. An optional title sits in a white band on top.
#include <cstdint>
#include <span>
#include <string>

#include "analysis/domain.hpp"

namespace crumble {

struct CrackMapOptions {
  int width_px = 1000;   // image width; the height follows the domain's aspect ratio
  std::string title;     // empty: no title band
  bool periodic_x = true;
};

// Where the domain lands in the image.
struct CrackMapGeometry {
  double scale = 1;       // pixels per unit length
  double x0 = 0, y1 = 0;  // domain corner mapped to (0, top_px)
  int width_px = 0, height_px = 0, top_px = 0;  // image size; title band height
  double px(double x) const { return (x - x0) * scale; }
  double py(double y) const { return top_px + (y1 - y) * scale; }
};

// Throws std::invalid_argument on a bad domain or a width outside [16, 20000] px
// (or a height above 20000 px).
CrackMapGeometry crack_map_geometry(const Domain& domain, const CrackMapOptions& options);

// x, y, radius, crack: one entry per powder (crack != 0 draws it black). Throws
// std::invalid_argument on mismatched lengths, std::runtime_error when cairo fails
// to draw or to write `path`.
void write_crack_map_png(const std::string& path, std::span<const double> x, std::span<const double> y,
                         std::span<const double> radius, std::span<const std::uint8_t> crack, const Domain& domain,
                         const CrackMapOptions& options = {});

}  // namespace crumble
