#include "io/frame_png.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace crumble {

Rgb broken_colour(double broken) {
  if (broken < 0.5) return 0xd1d1d1;
  if (broken < 1.5) return 0xf28c1a;
  if (broken < 2.5) return 0xc81e0d;
  return 0x000000;
}

Rgb speed_colour(double speed, double vmax) {
  // Piecewise-linear ramp through dark blue, cyan, yellow, red.
  static constexpr double stops[4][3] = {{0.05, 0.05, 0.35}, {0.0, 0.75, 0.85}, {0.98, 0.9, 0.1}, {0.85, 0.05, 0.05}};
  double f = vmax > 0 ? std::clamp(speed / vmax, 0.0, 1.0) : 0.0;
  f = std::round(f * 31.0) / 31.0;
  const double s = f * 3.0;
  const int k = std::min(2, static_cast<int>(s));
  const double t = s - k;
  Rgb c = 0;
  for (int ch = 0; ch < 3; ++ch) {
    const double v = stops[k][ch] + t * (stops[k + 1][ch] - stops[k][ch]);
    c = (c << 8) | static_cast<Rgb>(std::lround(255.0 * v));
  }
  return c;
}

Rgb group_colour(double group) {
  if (group > 1.5) return 0x808080;  // rigid: the gray layer
  if (group > 0.5) return 0x1a1a1a;  // fixed: the black layer
  return 0xd1d1d1;
}

void write_frame_png(const std::string& path, std::span<const double> x, std::span<const double> y,
                     std::span<const double> radius, std::span<const Rgb> colour, const Domain& d,
                     const CrackMapOptions& o) {
  if (y.size() != x.size() || radius.size() != x.size() || colour.size() != x.size())
    throw std::invalid_argument("frame: x, y, radius and colour must have one entry per powder");
  const CrackMapGeometry g = crack_map_geometry(d, o);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surf(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, g.width_px, g.height_px), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surf.get()), cairo_destroy);
  cairo_t* c = cr.get();
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);
  cairo_save(c);
  cairo_rectangle(c, 0, g.top_px, g.width_px, g.height_px - g.top_px);
  cairo_clip(c);
  // One path per colour (few colours), powders in index order within it.
  std::map<Rgb, std::vector<std::size_t>> by_colour;
  for (std::size_t i = 0; i < x.size(); ++i) by_colour[colour[i]].push_back(i);
  const double w = d.width();
  for (const auto& [rgb, idx] : by_colour) {
    cairo_new_path(c);
    for (const std::size_t i : idx) {
      double xi = x[i];
      if (o.periodic_x) xi -= w * std::floor((xi - d.x0) / w);
      const double r = radius[i];
      for (double shift : {0.0, -w, w}) {
        const double xs = xi + shift;
        if (shift != 0.0 && (!o.periodic_x || xs + r < d.x0 || xs - r > d.x1)) continue;
        cairo_new_sub_path(c);
        cairo_arc(c, g.px(xs), g.py(y[i]), r * g.scale, 0, 2 * std::numbers::pi);
      }
    }
    cairo_set_source_rgb(c, ((rgb >> 16) & 255) / 255.0, ((rgb >> 8) & 255) / 255.0, (rgb & 255) / 255.0);
    cairo_fill(c);
  }
  cairo_restore(c);
  if (!o.title.empty()) {
    cairo_set_source_rgb(c, 0, 0, 0);
    cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, 0.6 * g.top_px);
    cairo_move_to(c, 0.3 * g.top_px, 0.75 * g.top_px);
    cairo_show_text(c, o.title.c_str());
  }
  if (cairo_status(c) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("frame: cairo: ") + cairo_status_to_string(cairo_status(c)));
  cairo_surface_flush(surf.get());
  const cairo_status_t st = cairo_surface_write_to_png(surf.get(), path.c_str());
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("frame: cannot write '" + path + "': " + cairo_status_to_string(st));
}

}  // namespace crumble
