#pragma once
// Analysis of one run's fracture (section 4): crack powders and clusters from the
// contacts lost since the fracture stage began, D_f by box counting over the kept
// crack powders (as discs, periodic in x), and the crack map PNG (Fig. 3).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "analysis/box_count.hpp"
#include "analysis/cracks.hpp"
#include "analysis/fragments.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

namespace crumble {

struct RunAnalysisOptions {
  int lost_contacts = 1;   // analysis.lost_contacts
  int min_cluster = 7;     // analysis.min_cluster
  int map_width = 1600;    // analysis.map_width
  double box_min_size = 1.0;       // analysis.box_min_size: smallest box, in mean diameters
  double box_min_occupancy = 8.0;  // analysis.box_min_occupancy: the fit window's saturated-end cut
  std::string map_path;    // empty: no PNG
  std::string title;
};

struct RunAnalysis {
  CrackResult cracks;
  BoxCountResult boxes;
  FragmentResult fragments;  // pieces of the final contact network (layers included)
  std::size_t min_cluster = 7;
  bool has_fractal = false;  // false when fewer than 2 crack powders remain
  std::size_t initial_contacts = 0, broken_contacts = 0;
  // Share of the kept crack powders per tenth of the height (analysis/crack_profile.hpp);
  // empty when none is kept.
  std::vector<double> height_profile;
  // Share of all powders in the largest fragment (0 if none).
  double largest_fragment_fraction() const;
  // Keys for summary.json (fractal_dimension, fractal_fit_r2, crack_powders, ...).
  std::vector<std::pair<std::string, std::string>> json_items() const;
};

RunAnalysis analyze_fracture(const Particles& p, const Box& box,
                             const std::vector<std::pair<std::int64_t, std::int64_t>>& initial,
                             const std::vector<std::pair<std::int64_t, std::int64_t>>& final_contacts,
                             const RunAnalysisOptions& o);

// The crack powders alone, exactly as analyze_fracture finds them (the layers' own
// contacts join clusters along them); for the fracture stage's saturation end.
CrackResult find_run_cracks(const Particles& p, const Box& box,
                            const std::vector<std::pair<std::int64_t, std::int64_t>>& initial,
                            const std::vector<std::pair<std::int64_t, std::int64_t>>& final_contacts,
                            int lost_contacts, int min_cluster);

}  // namespace crumble
