#include "analysis/fragments.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "analysis/union_find.hpp"

namespace crumble {

std::size_t FragmentResult::count(std::size_t min_size) const {
  return static_cast<std::size_t>(
      std::count_if(sizes.begin(), sizes.end(), [&](std::size_t s) { return s >= min_size; }));
}

FragmentResult find_fragments(std::span<const std::int64_t> ids, std::span<const ContactPair> contacts) {
  const std::size_t n = ids.size();
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (!index.emplace(ids[i], i).second)
      throw std::invalid_argument("find_fragments: powder id " + std::to_string(ids[i]) + " appears twice");
  auto at = [&](std::int64_t id) {
    const auto it = index.find(id);
    if (it == index.end()) throw std::invalid_argument("find_fragments: unknown powder id " + std::to_string(id));
    return it->second;
  };
  UnionFind uf(n);
  for (const auto& c : contacts) uf.unite(at(c.a), at(c.b));
  // Pieces ordered by size (largest first), ties by their lowest powder index.
  std::vector<std::size_t> roots;
  for (std::size_t i = 0; i < n; ++i)
    if (uf.find(i) == i) roots.push_back(i);
  std::vector<std::size_t> first(n, n);
  for (std::size_t i = n; i-- > 0;) first[uf.find(i)] = i;
  std::stable_sort(roots.begin(), roots.end(), [&](std::size_t a, std::size_t b) {
    return uf.size[a] != uf.size[b] ? uf.size[a] > uf.size[b] : first[a] < first[b];
  });
  FragmentResult r;
  std::vector<int> label_of_root(n, -1);
  for (std::size_t k = 0; k < roots.size(); ++k) {
    label_of_root[roots[k]] = static_cast<int>(k);
    r.sizes.push_back(uf.size[roots[k]]);
  }
  r.label.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.label[i] = label_of_root[uf.find(i)];
  return r;
}

}  // namespace crumble
