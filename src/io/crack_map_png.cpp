#include "io/crack_map_png.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

namespace crumble {

CrackMapGeometry crack_map_geometry(const Domain& d, const CrackMapOptions& o) {
  d.validate();
  if (o.width_px < 16 || o.width_px > 20000)
    throw std::invalid_argument("crack map: width " + std::to_string(o.width_px) + " px must be in [16, 20000]");
  CrackMapGeometry g;
  g.scale = o.width_px / d.width();
  g.x0 = d.x0, g.y1 = d.y1;
  g.width_px = o.width_px;
  g.top_px = o.title.empty() ? 0 : std::max(16, o.width_px / 25);
  const double h = std::ceil(d.height() * g.scale);
  if (h + g.top_px > 20000) throw std::invalid_argument("crack map: image height above 20000 px; lower the width");
  g.height_px = g.top_px + std::max(1, static_cast<int>(h));
  return g;
}

void write_crack_map_png(const std::string& path, std::span<const double> x, std::span<const double> y,
                         std::span<const double> radius, std::span<const std::uint8_t> crack, const Domain& d,
                         const CrackMapOptions& o) {
  if (y.size() != x.size() || radius.size() != x.size() || crack.size() != x.size())
    throw std::invalid_argument("crack map: x, y, radius and crack must have one entry per powder");
  const CrackMapGeometry g = crack_map_geometry(d, o);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surf(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, g.width_px, g.height_px), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surf.get()), cairo_destroy);
  cairo_t* c = cr.get();
  cairo_set_source_rgb(c, 1, 1, 1);
  cairo_paint(c);

  // The sample area only; discs poking out past the walls are cut at the frame.
  cairo_save(c);
  cairo_rectangle(c, 0, g.top_px, g.width_px, g.height_px - g.top_px);
  cairo_clip(c);
  const double w = d.width();
  auto draw = [&](bool cracks) {
    cairo_new_path(c);
    for (std::size_t i = 0; i < x.size(); ++i) {
      if ((crack[i] != 0) != cracks) continue;
      double xi = x[i];
      if (o.periodic_x) xi -= w * std::floor((xi - d.x0) / w);
      const double r = radius[i];
      // The wrapped image on the far side when the disc crosses x0 or x1.
      for (double shift : {0.0, -w, w}) {
        const double xs = xi + shift;
        if (shift != 0.0 && (!o.periodic_x || xs + r < d.x0 || xs - r > d.x1)) continue;
        cairo_new_sub_path(c);
        cairo_arc(c, g.px(xs), g.py(y[i]), r * g.scale, 0, 2 * std::numbers::pi);
      }
    }
    cairo_fill(c);
  };
  cairo_set_source_rgb(c, 0.82, 0.82, 0.82);  // pale grey: intact powders
  draw(false);
  cairo_set_source_rgb(c, 0, 0, 0);  // black: crack powders
  draw(true);
  cairo_restore(c);

  if (!o.title.empty()) {
    cairo_set_source_rgb(c, 0, 0, 0);
    cairo_select_font_face(c, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, 0.6 * g.top_px);
    cairo_move_to(c, 0.3 * g.top_px, 0.75 * g.top_px);
    cairo_show_text(c, o.title.c_str());
  }
  if (cairo_status(c) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("crack map: cairo: ") + cairo_status_to_string(cairo_status(c)));
  cairo_surface_flush(surf.get());
  const cairo_status_t st = cairo_surface_write_to_png(surf.get(), path.c_str());
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("crack map: cannot write '" + path + "': " + cairo_status_to_string(st));
}

}  // namespace crumble
