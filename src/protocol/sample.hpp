#pragma once
// The paper's initial sample (section 3): nx x ny powders on a grid, no two touching,
// radii Gaussian with mean a0 and sigma = Delta a0 / 100, truncated. The grid is square,
// or hexagonal (odd rows shifted by half a pitch, rows sqrt(3)/2 pitch apart), or the
// powders of the hexagonal grid placed at random in its box, reproducible from the seed.
#include <cstdint>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace crumble {

struct SampleSpec {
  int nx = 200, ny = 200;
  double a0 = 1e-4;         // [m]
  double delta = 0.0;       // [%]
  double truncation = 3.0;  // [sigma]
  std::uint64_t seed = 1;
  double spacing = 1.1;     // pitch / largest possible diameter
  double jitter = 0.02;     // offset / pitch
  bool hex = false;         // hexagonal grid instead of square
  bool random = false;      // the hexagonal grid's count and box, the powders at random (hex set too)
  double rho = 2.48e3;
};

struct Sample {
  Particles p;
  Box box;       // x periodic over the grid width; y from 0 to the top of the grid
  double pitch;  // grid spacing [m]
};

Sample make_sample(const SampleSpec& s);
// The largest grid offset (per coordinate, as a fraction of the pitch) that keeps every
// two neighbours apart at the largest radius: 0.5 (1 - 1/spacing) on the square grid's
// axis neighbours, 1/(1 + sqrt 3) (1 - 1/spacing) on the hexagonal grid's diagonal ones.
double max_jitter(const SampleSpec& s);

}  // namespace crumble
