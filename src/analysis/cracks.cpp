#include "analysis/cracks.hpp"

#include "analysis/union_find.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace crumble {

namespace {

using Edge = std::pair<std::size_t, std::size_t>;  // powder indices, first < second

// Index pairs, each ordered and listed once, sorted.
std::vector<Edge> to_edges(std::span<const ContactPair> pairs, const std::unordered_map<std::int64_t, std::size_t>* index,
                           std::size_t n, const char* which) {
  std::vector<Edge> e;
  e.reserve(pairs.size());
  auto look = [&](std::int64_t v, std::size_t k) -> std::size_t {
    if (index) {
      const auto it = index->find(v);
      if (it == index->end())
        throw std::invalid_argument(std::string("find_cracks: ") + which + " contact " + std::to_string(k) +
                                    " names unknown powder id " + std::to_string(v));
      return it->second;
    }
    if (v < 0 || static_cast<std::size_t>(v) >= n)
      throw std::invalid_argument(std::string("find_cracks: ") + which + " contact " + std::to_string(k) +
                                  " names powder index " + std::to_string(v) + " outside [0, " + std::to_string(n) + ")");
    return static_cast<std::size_t>(v);
  };
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::size_t a = look(pairs[k].a, k), b = look(pairs[k].b, k);
    if (a == b)
      throw std::invalid_argument(std::string("find_cracks: ") + which + " contact " + std::to_string(k) +
                                  " joins a powder to itself");
    e.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

CrackResult analyse(std::size_t n, const std::vector<Edge>& initial, const std::vector<Edge>& fin,
                    const CrackOptions& o) {
  if (o.threshold < 1) throw std::invalid_argument("find_cracks: threshold must be >= 1");
  if (o.min_cluster < 1) throw std::invalid_argument("find_cracks: min_cluster must be >= 1");
  CrackResult r;
  r.lost.assign(n, 0);
  // Both lists are sorted: a merge finds the initial contacts missing at the end.
  std::size_t k = 0;
  for (const Edge& e : initial) {
    while (k < fin.size() && fin[k] < e) ++k;
    if (k < fin.size() && fin[k] == e) continue;
    ++r.lost[e.first], ++r.lost[e.second];
  }
  r.crack.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (r.lost[i] >= o.threshold) r.crack[i] = 1, ++r.n_crack;

  UnionFind uf(n);
  for (const Edge& e : initial)
    if (r.crack[e.first] && r.crack[e.second]) uf.unite(e.first, e.second);

  r.kept.assign(n, 0);
  r.cluster.assign(n, -1);
  std::vector<int> label_of_root(n, -1);
  std::vector<std::uint8_t> seen(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!r.crack[i]) continue;
    const std::size_t root = uf.find(i);
    const std::size_t sz = uf.size[root];
    if (sz < static_cast<std::size_t>(o.min_cluster)) {
      if (!seen[root]) seen[root] = 1, ++r.n_dropped_clusters;
      ++r.n_dropped_powders;
      continue;
    }
    if (label_of_root[root] < 0) {
      label_of_root[root] = static_cast<int>(r.cluster_sizes.size());
      r.cluster_sizes.push_back(sz);
    }
    r.cluster[i] = label_of_root[root];
    r.kept[i] = 1;
    ++r.n_kept;
  }
  return r;
}

}  // namespace

CrackResult find_cracks(std::span<const std::int64_t> ids, std::span<const ContactPair> initial,
                        std::span<const ContactPair> final_contacts, const CrackOptions& o) {
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (!index.emplace(ids[i], i).second)
      throw std::invalid_argument("find_cracks: powder id " + std::to_string(ids[i]) + " appears twice");
  return analyse(ids.size(), to_edges(initial, &index, ids.size(), "initial"),
                 to_edges(final_contacts, &index, ids.size(), "final"), o);
}

CrackResult find_cracks(std::size_t n, std::span<const ContactPair> initial, std::span<const ContactPair> final_contacts,
                        const CrackOptions& o) {
  return analyse(n, to_edges(initial, nullptr, n, "initial"), to_edges(final_contacts, nullptr, n, "final"), o);
}

}  // namespace crumble
