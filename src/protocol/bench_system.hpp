#pragma once
// The throughput systems of `crumble bench`.
// lattice: equal powders on a hexagonal lattice, periodic in x and y, random velocities
//   with zero net momentum, every listed pair touching (docs/lammps_reference.md).
// packing: what a run spends its time on: the paper's material with the run defaults,
//   Gaussian radii (Delta), a dense hexagonal packing (pitch = mean diameter, so about
//   half the neighbours overlap), the black layer fixed and the gray layer driven at
//   V_e under P_1 as in the fracture stage, the neighbour list rebuilt as it shears.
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

struct PackingSpec {
  int per_row = 200, rows = 200;
  double delta = 3.0;        // [%]
  double chi = 1.0;          // [%]
  double pitch = 1.0;        // lattice pitch in mean diameters
  std::uint64_t seed = 1;
};

// Fills e as above (time step and skin from the run defaults) and calls init().
void make_packing_system(Engine& e, const PackingSpec& s);

}  // namespace crumble
