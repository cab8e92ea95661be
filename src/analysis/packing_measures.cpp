#include "analysis/packing_measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/bond_order.hpp"
#include "analysis/close_pairs.hpp"
#include "analysis/local_free_area.hpp"
#include "analysis/rigidity.hpp"

namespace crumble {

namespace {

void order_measure(const PackingInput& in, PackingReport& out) {
  const auto psi = bond_order(in.t, 6);
  OrderOptions o;
  o.crystal_threshold = in.o.crystal_psi6;
  o.bin_width = in.diameter;
  o.range = in.o.g6_range * in.diameter;
  const OrderResult r = order_statistics(in.p.x, in.p.y, psi, in.include, in.p.xlo, in.p.xhi, o);
  out.scalars.emplace_back("psi6_global", r.global);
  out.scalars.emplace_back("psi6_local", r.local);
  out.scalars.emplace_back("crystalline_fraction", r.crystalline_fraction);
  out.scalars.emplace_back("g6_decay_length", r.decay_length / in.diameter);
  out.scalars.emplace_back("order_powders", static_cast<double>(r.powders));
  std::vector<double> mag(psi.size()), orient(psi.size());
  for (std::size_t i = 0; i < psi.size(); ++i) {
    mag[i] = std::abs(psi[i]);
    orient[i] = std::arg(psi[i]) / 6.0;  // the local lattice's angle, modulo 60 degrees
  }
  out.fields.emplace_back("psi6", std::move(mag));
  out.fields.emplace_back("psi6_angle", std::move(orient));
}

void free_area_measure(const PackingInput& in, PackingReport& out) {
  std::vector<double> s = local_free_area(in.t, in.p.radius);
  LocalFreeAreaOptions o;
  o.large_hole = in.o.large_hole;
  const LocalFreeAreaStats r = local_free_area_stats(s, in.include, in.p.crack, o);
  out.scalars.emplace_back("local_free_area_mean", r.mean);
  out.scalars.emplace_back("local_free_area_sd", r.sd);
  out.scalars.emplace_back("large_hole_fraction", r.large_hole_fraction);
  out.scalars.emplace_back("crack_local_free_area_mean", r.crack_mean);
  out.scalars.emplace_back("local_free_area_crack_rank_corr", r.crack_rank_correlation);
  out.fields.emplace_back("local_free_area", std::move(s));
  out.fields.emplace_back("cell_area", in.t.area);
}

void rigidity_measure(const PackingInput& in, PackingReport& out) {
  const auto contacts = overlapping_pairs(in.p.x, in.p.y, in.p.radius, in.p.xlo, in.p.xhi);
  const CoordinationResult r =
      coordination_statistics(in.p.x.size(), contacts, in.include, in.o.frictional, in.o.rattler_contacts);
  out.scalars.emplace_back("isostatic_coordination", r.isostatic);
  out.scalars.emplace_back("free_coordination", r.mean);
  out.scalars.emplace_back("backbone_coordination", r.backbone);
  out.scalars.emplace_back("coordination_excess", r.excess);
  out.scalars.emplace_back("rattler_fraction", r.rattler_fraction);
  std::vector<double> z(in.p.x.size(), 0.0);
  for (const auto& [i, j] : contacts) z[i] += 1, z[j] += 1;
  out.fields.emplace_back("contacts", std::move(z));
}

}  // namespace

const std::vector<PackingMeasure>& packing_measures() {
  static const std::vector<PackingMeasure> m = {
      {"order",
       {"psi6_global", "psi6_local", "crystalline_fraction", "g6_decay_length", "order_powders"},
       order_measure},
      {"local_free_area",
       {"local_free_area_mean", "local_free_area_sd", "large_hole_fraction", "crack_local_free_area_mean",
        "local_free_area_crack_rank_corr"},
       free_area_measure},
      {"rigidity",
       {"isostatic_coordination", "free_coordination", "backbone_coordination", "coordination_excess",
        "rattler_fraction"},
       rigidity_measure},
  };
  return m;
}

std::vector<std::string> packing_keys() {
  std::vector<std::string> k;
  for (const auto& m : packing_measures()) k.insert(k.end(), m.keys.begin(), m.keys.end());
  return k;
}

double PackingReport::value(const std::string& key) const {
  for (const auto& [k, v] : scalars)
    if (k == key) return v;
  return std::numeric_limits<double>::quiet_NaN();
}

const std::vector<double>* PackingReport::field(const std::string& name) const {
  for (const auto& [k, v] : fields)
    if (k == name) return &v;
  return nullptr;
}

PackingReport measure_packing(const Packing& p, const PackingOptions& o) {
  const std::size_t n = p.x.size();
  if (n == 0 || p.y.size() != n || p.radius.size() != n || p.group.size() != n ||
      (!p.crack.empty() && p.crack.size() != n))
    throw std::invalid_argument("measure_packing: x, y, radius, group (and crack) need one value per powder");
  // The strip: the packing's extent in y, from the lowest to the highest powder edge.
  double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo, d = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ylo = std::min(ylo, p.y[i] - p.radius[i]);
    yhi = std::max(yhi, p.y[i] + p.radius[i]);
    d += 2.0 * p.radius[i] / static_cast<double>(n);
  }
  const Tessellation t = radical_tessellation(p.x, p.y, p.radius, p.xlo, p.xhi, ylo, yhi);
  std::vector<std::uint8_t> include(n);
  for (std::size_t i = 0; i < n; ++i) include[i] = static_cast<Group>(p.group[i]) == Group::Free && !t.edge[i] ? 1 : 0;
  PackingReport out;
  const PackingInput in{p, t, include, d > 0 ? d : 1.0, o};
  for (const auto& m : packing_measures()) m.run(in, out);
  std::vector<double> edge(t.edge.begin(), t.edge.end());
  out.fields.emplace_back("tessellation_edge", std::move(edge));
  return out;
}

PackingReport measure_packing(const Particles& p, const Box& box, std::span<const std::uint8_t> crack_by_id,
                              const PackingOptions& o) {
  std::vector<std::uint8_t> crack;
  if (!crack_by_id.empty()) {
    crack.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto id = static_cast<std::size_t>(p.id[i]);
      if (id >= crack_by_id.size()) throw std::invalid_argument("measure_packing: a powder id without a crack flag");
      crack[i] = crack_by_id[id];
    }
  }
  const Packing pk{p.x, p.y, p.radius, p.group, crack, box.xlo, box.xhi};
  return measure_packing(pk, o);
}

}  // namespace crumble
