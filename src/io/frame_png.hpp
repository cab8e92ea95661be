#pragma once
// One movie frame: every powder a disc of its own colour, drawn like the crack map
// (io/crack_map_png: same geometry, periodic in x, y up, title band on top).
#include <cstdint>
#include <span>
#include <string>

#include "analysis/domain.hpp"
#include "io/crack_map_png.hpp"

namespace crumble {

// 0xRRGGBB.
using Rgb = std::uint32_t;

// Colour scales of `crumble movie`.
Rgb broken_colour(double broken);         // 0 pale grey, 1 orange, 2 red, >= 3 black
Rgb speed_colour(double speed, double vmax);  // dark blue (rest) .. yellow .. red (>= vmax), 32 levels
Rgb group_colour(double group);           // free pale grey, fixed (black layer) black, rigid (gray layer) grey

// Writes the frame as PNG. Throws like write_crack_map_png.
void write_frame_png(const std::string& path, std::span<const double> x, std::span<const double> y,
                     std::span<const double> radius, std::span<const Rgb> colour, const Domain& domain,
                     const CrackMapOptions& options);

}  // namespace crumble
