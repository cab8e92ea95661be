#pragma once
// The standard throughput system of `crumble bench`: equal powders on a hexagonal
// lattice, periodic in x and y, random velocities with zero net momentum.
#include <cstdint>

#include "integrate/engine.hpp"

namespace crumble {

struct BenchSpec {
  int per_row = 200, rows = 200;   // rows must be even for periodic y
  double a = 1e-4;                 // radius [m]
  double spacing = 0.99;           // nearest-neighbour distance in units of 2a
  double v_sigma = 0.1;            // velocity std dev per component [m/s]
  double dt = 2e-8;                // [s]
  double chi = 0.0;                // [%]
  std::uint64_t seed = 12345;
};

// Fills e (particles, box, contact params with the paper's material, dt) and calls init().
void make_bench_system(Engine& e, const BenchSpec& s);

}  // namespace crumble
