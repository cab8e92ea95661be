#pragma once
// Deterministic parallel sums: fixed blocks summed in parallel, then the block sums
// added in order, so the result is the same bit for bit for any thread count.
#include <array>
#include <cstddef>
#include <vector>

namespace crumble {

inline constexpr std::size_t reduce_block = 2048;

// Sums f(i) over [0, n) for M components; f(i, acc) adds into acc[0..M).
template <std::size_t M, class F>
std::array<double, M> deterministic_sum(std::size_t n, F&& f) {
  const std::size_t nb = (n + reduce_block - 1) / reduce_block;
  std::vector<std::array<double, M>> part(nb);
#pragma omp parallel for schedule(static) if (nb > 2)
  for (std::size_t b = 0; b < nb; ++b) {
    std::array<double, M> acc{};
    const std::size_t e = (b + 1) * reduce_block < n ? (b + 1) * reduce_block : n;
    for (std::size_t i = b * reduce_block; i < e; ++i) f(i, acc);
    part[b] = acc;
  }
  std::array<double, M> tot{};
  for (const auto& a : part)
    for (std::size_t m = 0; m < M; ++m) tot[m] += a[m];
  return tot;
}

}  // namespace crumble

namespace crumble {
// Loops shorter than this run on one thread: a parallel region costs more than it saves.
inline constexpr std::size_t parallel_min = 4096;
}  // namespace crumble
