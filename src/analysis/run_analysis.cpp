#include "analysis/run_analysis.hpp"

#include <algorithm>
#include <numeric>

#include "analysis/crack_profile.hpp"
#include "analysis/layer_contacts.hpp"
#include "io/crack_map_png.hpp"
#include "io/json.hpp"

namespace crumble {

CrackResult find_run_cracks(const Particles& p, const Box& box,
                            const std::vector<std::pair<std::int64_t, std::int64_t>>& initial,
                            const std::vector<std::pair<std::int64_t, std::int64_t>>& final_contacts,
                            int lost_contacts, int min_cluster) {
  std::vector<ContactPair> ini, fin;
  ini.reserve(initial.size());
  fin.reserve(final_contacts.size());
  for (const auto& [a, b] : initial) ini.push_back({a, b});
  for (const auto& [a, b] : final_contacts) fin.push_back({a, b});
  // Contacts inside the boundary layers never break but connect clusters along them.
  for (const auto& [a, b] : layer_contacts(p, box)) {
    ini.push_back({a, b});
    fin.push_back({a, b});
  }
  return find_cracks(std::span<const std::int64_t>(p.id), ini, fin, CrackOptions{lost_contacts, min_cluster});
}

RunAnalysis analyze_fracture(const Particles& p, const Box& box,
                             const std::vector<std::pair<std::int64_t, std::int64_t>>& initial,
                             const std::vector<std::pair<std::int64_t, std::int64_t>>& final_contacts,
                             const RunAnalysisOptions& o) {
  RunAnalysis r;
  r.initial_contacts = initial.size();
  {
    std::vector<std::pair<std::int64_t, std::int64_t>> lost;
    std::set_difference(initial.begin(), initial.end(), final_contacts.begin(), final_contacts.end(),
                        std::back_inserter(lost));
    r.broken_contacts = lost.size();
  }
  r.cracks = find_run_cracks(p, box, initial, final_contacts, o.lost_contacts, o.min_cluster);
  {
    // Fragments: pieces held together by the contacts that never broke (initial and
    // still touching); contacts formed during the shear do not heal a crack here.
    std::vector<std::pair<std::int64_t, std::int64_t>> kept;
    std::set_intersection(initial.begin(), initial.end(), final_contacts.begin(), final_contacts.end(),
                          std::back_inserter(kept));
    std::vector<ContactPair> unbroken;
    for (const auto& [a, b] : kept) unbroken.push_back({a, b});
    for (const auto& [a, b] : layer_contacts(p, box)) unbroken.push_back({a, b});
    r.fragments = find_fragments(std::span<const std::int64_t>(p.id), unbroken);
  }
  r.min_cluster = static_cast<std::size_t>(o.min_cluster);
  r.height_profile = crack_height_profile(p.y, r.cracks.kept);

  // Domain: the box width (periodic) and the packing's height.
  double ylo = 1e300, yhi = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ylo = std::min(ylo, p.y[i] - p.radius[i]);
    yhi = std::max(yhi, p.y[i] + p.radius[i]);
  }
  const Domain dom{box.xlo, box.xhi, ylo, yhi};
  std::vector<double> x, y, rad;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (r.cracks.kept[i]) {
      x.push_back(box.wrap_x(p.x[i]));
      y.push_back(p.y[i]);
      rad.push_back(p.radius[i]);
    }
  if (x.size() >= 2) {
    BoxCountOptions bo;
    bo.periodic_x = true;
    bo.min_size = o.box_min_size * 2.0 * std::accumulate(p.radius.begin(), p.radius.end(), 0.0) /
                  static_cast<double>(p.size());
    bo.min_occupancy = o.box_min_occupancy;
    r.boxes = box_count(x, y, rad, dom, bo);
    r.has_fractal = true;
  }
  if (!o.map_path.empty()) {
    std::vector<double> ax(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) ax[i] = box.wrap_x(p.x[i]);
    CrackMapOptions mo;
    mo.width_px = o.map_width;
    mo.title = o.title;
    mo.periodic_x = true;
    write_crack_map_png(o.map_path, ax, p.y, p.radius, r.cracks.kept, dom, mo);
  }
  return r;
}

double RunAnalysis::largest_fragment_fraction() const {
  const auto& fs = fragments.sizes;
  return fs.empty() ? 0.0 : static_cast<double>(fs[0]) / static_cast<double>(cracks.lost.size());
}

std::vector<std::pair<std::string, std::string>> RunAnalysis::json_items() const {
  std::vector<std::pair<std::string, std::string>> j;
  j.emplace_back("fractal_dimension", has_fractal ? json_num(boxes.fractal_dimension) : "null");
  j.emplace_back("fractal_fit_r2", has_fractal ? json_num(boxes.r2) : "null");
  j.emplace_back("crack_powders", json_num(static_cast<std::int64_t>(cracks.n_kept)));
  j.emplace_back("crack_clusters", json_num(static_cast<std::int64_t>(cracks.cluster_sizes.size())));
  j.emplace_back("crack_powders_before_cut", json_num(static_cast<std::int64_t>(cracks.n_crack)));
  j.emplace_back("dropped_clusters", json_num(static_cast<std::int64_t>(cracks.n_dropped_clusters)));
  j.emplace_back("initial_contacts", json_num(static_cast<std::int64_t>(initial_contacts)));
  j.emplace_back("broken_contacts", json_num(static_cast<std::int64_t>(broken_contacts)));
  // Fragments: all pieces, pieces of at least min_cluster powders, the largest's share.
  const auto& fs = fragments.sizes;
  const double n = static_cast<double>(cracks.lost.size());
  j.emplace_back("fragments", json_num(static_cast<std::int64_t>(fs.size())));
  j.emplace_back("fragments_min_cluster", json_num(static_cast<std::int64_t>(fragments.count(min_cluster))));
  j.emplace_back("largest_fragment_fraction", json_num(largest_fragment_fraction()));
  j.emplace_back("second_fragment_fraction", json_num(fs.size() < 2 ? 0.0 : static_cast<double>(fs[1]) / n));
  {
    std::vector<double> sizes;
    for (const auto s : fs)
      if (s >= min_cluster) sizes.push_back(static_cast<double>(s));
    j.emplace_back("fragment_sizes", json_array(sizes));
  }
  // Where the cracks are: lowest and highest tenth of the height, and all ten.
  const bool prof = !height_profile.empty();
  j.emplace_back("crack_bottom_fraction", prof ? json_num(height_profile.front()) : "null");
  j.emplace_back("crack_top_fraction", prof ? json_num(height_profile.back()) : "null");
  j.emplace_back("crack_height_profile", json_array(height_profile));
  if (has_fractal) {
    std::vector<double> counts(boxes.counts.begin(), boxes.counts.end());
    JsonObject fit;
    fit.integer("first", static_cast<std::int64_t>(boxes.fit_first))
        .integer("last", static_cast<std::int64_t>(boxes.fit_last))
        .num("min_size", boxes.sizes[boxes.fit_first])
        .num("max_size", boxes.sizes[boxes.fit_last])
        .raw("relaxed", boxes.window_relaxed ? "true" : "false")
        .num("extent", boxes.extent);
    j.emplace_back("box_sizes", json_array(boxes.sizes));
    j.emplace_back("box_counts", json_array(counts));
    j.emplace_back("fractal_fit_window", fit.text());
  }
  return j;
}

}  // namespace crumble
