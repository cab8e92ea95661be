#pragma once
// Measures of the packing at the start of the fracture stage (the end of the
// relaxation, the state eq. (4)'s S_f reads), from its radical tessellation (periodic in
// x, closed at the lowest and highest powder edge). The registry in packing_measures.cpp
// holds one line per measure; each adds its scalars (summary.json, sweep.csv) and
// per-powder fields. A measure's statistics cover the free powders whose cells do not
// touch the y bounds (the layers' powders are neighbours, not samples).
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "analysis/tessellation.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

namespace crumble {

struct PackingOptions {
  double crystal_psi6 = 0.7;  // analysis.crystal_psi6
  double large_hole = 0.2;    // analysis.large_hole
  double g6_range = 20.0;     // analysis.g6_range, in mean diameters
  bool frictional = true;     // the fracture stage's mu > 0: z_iso = 3, else 4 (rigidity.hpp)
  int rattler_contacts = 2;   // analysis.rattler_contacts
};

struct Packing {
  std::span<const double> x, y, radius;
  std::span<const std::uint8_t> group;  // Group per powder
  std::span<const std::uint8_t> crack;  // 1: a crack powder at the end of the fracture; empty: not known
  double xlo = 0, xhi = 1;
};

struct PackingReport {
  std::vector<std::pair<std::string, double>> scalars;              // NaN: null
  std::vector<std::pair<std::string, std::vector<double>>> fields;  // per powder, the packing's order
  double value(const std::string& key) const;                       // NaN if absent
  const std::vector<double>* field(const std::string& name) const;  // nullptr if absent
};

struct PackingInput {
  const Packing& p;
  const Tessellation& t;
  std::span<const std::uint8_t> include;  // the powders the statistics cover
  double diameter;                        // mean powder diameter (length unit of the scalars)
  const PackingOptions& o;
};

struct PackingMeasure {
  const char* name;
  std::vector<std::string> keys;  // its scalars, in order
  void (*run)(const PackingInput&, PackingReport&);
};

// The registry, in the order the keys appear.
const std::vector<PackingMeasure>& packing_measures();
// Every measure's scalar keys, in order (summary.json, sweep.csv, summary.csv).
std::vector<std::string> packing_keys();

// Tessellates and runs every measure. Throws std::invalid_argument on an empty or
// inconsistent packing.
PackingReport measure_packing(const Packing& p, const PackingOptions& o);
// The same for particles in a box; crack_by_id: one flag per powder id, or empty.
PackingReport measure_packing(const Particles& p, const Box& box, std::span<const std::uint8_t> crack_by_id,
                              const PackingOptions& o);

}  // namespace crumble
