#pragma once
// Disjoint sets over 0 .. n-1 (connected components of contact networks).
#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

namespace crumble {

struct UnionFind {
  std::vector<std::size_t> parent, size;
  explicit UnionFind(std::size_t n) : parent(n), size(n, 1) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];  // path halving
    return v;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a, size[a] += size[b];
  }
};

}  // namespace crumble
