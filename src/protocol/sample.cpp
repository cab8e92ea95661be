#include "protocol/sample.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace crumble {

double max_jitter(const SampleSpec& s) {
  // Two neighbours one pitch apart along (c, d) with |c| + |d| largest approach by
  // j (|c| + |d|) each: 1 on an axis, cos 60 + sin 60 = (1 + sqrt 3) / 2 on a diagonal.
  const double reach = s.hex ? 0.5 * (1.0 + std::sqrt(3.0)) : 1.0;
  return 0.5 * (1.0 - 1.0 / s.spacing) / reach;
}

namespace {
// sample.lattice = "random": positions drawn uniformly in the box, then pushed apart
// pair by pair (Gauss-Seidel sweeps, each overlap removed with a margin) while the
// discs grow in steps to their radius plus random_gap, until no two overlap and none
// crosses the box's bottom or top: a quench below jamming, which imposes no order.
constexpr double random_gap = 0.01;  // of a_i + a_j, so that no two powders touch
void place_at_random(std::vector<double>& x, std::vector<double>& y, const std::vector<double>& a, double w,
                     double h, std::mt19937_64& rng) {
  const std::size_t n = a.size();
  const double g = 1.0 + random_gap, amax = *std::max_element(a.begin(), a.end());
  double covered = 0;
  for (const double r : a) covered += std::numbers::pi * (g * r) * (g * r);
  // Random discs jam near 0.84 of the plane (monodisperse less far from it); stop well below.
  if (covered > 0.8 * w * h)
    throw std::invalid_argument("sample.lattice = \"random\": the box is too full for a random placement (more than "
                                "0.8 of it covered); raise sample.spacing");
  std::uniform_real_distribution<double> u(0.0, 1.0);
  x.resize(n), y.resize(n);
  auto clamp_y = [&](std::size_t i) { y[i] = std::clamp(y[i], g * a[i], h - g * a[i]); };
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = w * u(rng);
    y[i] = h * u(rng);
    clamp_y(i);
  }
  const double cell = 2.0 * g * amax * 1.05;
  const int cx = std::max(3, static_cast<int>(w / cell)), cy = std::max(1, static_cast<int>(h / cell));
  const double wx = w / cx, wy = h / cy;
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(cx) * cy);
  // The discs grow to their size in steps, each step's overlaps removed before the next.
  for (const double grow : {0.7, 0.8, 0.9, 0.95, 0.98, 1.0}) {
    const double f = g * grow;
    bool overlap = true;
    for (int sweep = 0; overlap; ++sweep) {
      if (sweep == 20000)
        throw std::invalid_argument(
            "sample.lattice = \"random\": the powders could not be pushed apart; raise sample.spacing");
      for (auto& c : cells) c.clear();
      for (std::size_t i = 0; i < n; ++i) {
        x[i] -= w * std::floor(x[i] / w);
        if (x[i] >= w) x[i] -= w;
        const int c = std::min(cx - 1, static_cast<int>(x[i] / wx));
        const int r = std::clamp(static_cast<int>(y[i] / wy), 0, cy - 1);
        cells[static_cast<std::size_t>(r) * cx + c].push_back(static_cast<std::uint32_t>(i));
      }
      overlap = false;
      for (int r = 0; r < cy; ++r)
        for (int c = 0; c < cx; ++c)
          for (const std::uint32_t i : cells[static_cast<std::size_t>(r) * cx + c])
            for (int dr = -1; dr <= 1; ++dr) {
              if (r + dr < 0 || r + dr >= cy) continue;
              for (int dc = -1; dc <= 1; ++dc)
                for (const std::uint32_t j : cells[static_cast<std::size_t>(r + dr) * cx + (c + dc + cx) % cx]) {
                  if (j <= i) continue;
                  double dx = x[j] - x[i];
                  dx -= w * std::nearbyint(dx / w);
                  const double dy = y[j] - y[i], d2 = dx * dx + dy * dy, want = f * (a[i] + a[j]);
                  if (d2 >= want * want) continue;
                  const double d = std::sqrt(d2);
                  overlap = true;
                  // Apart along the line of centres (any direction if they coincide), each by half the
                  // way to 0.5% beyond the distance wanted (without a margin chains of pairs cycle).
                  const double ex = d > 0 ? dx / d : 1.0, ey = d > 0 ? dy / d : 0.0, m = 0.5 * (1.005 * want - d);
                  x[i] -= m * ex, y[i] -= m * ey, x[j] += m * ex, y[j] += m * ey;
                  clamp_y(i), clamp_y(j);
                }
            }
    }
  }
}
}  // namespace

Sample make_sample(const SampleSpec& s) {
  if (s.nx < 3 || s.ny < 3) throw std::invalid_argument("sample grid must be at least 3 x 3");
  const double sigma = 0.01 * s.delta * s.a0;
  const double amax = s.a0 + s.truncation * sigma;
  if (s.a0 - s.truncation * sigma <= 0.0)
    throw std::invalid_argument("sample: a0 - truncation * sigma must stay positive");
  Sample out;
  out.pitch = s.spacing * 2.0 * amax;
  const double row = s.hex ? 0.5 * std::sqrt(3.0) * out.pitch : out.pitch;  // nearest neighbours stay one pitch apart
  // The gap left at the largest radius bounds the jitter so that no two powders touch.
  const double j = std::min(s.jitter, 0.999 * max_jitter(s)) * out.pitch;
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> g(s.a0, sigma > 0 ? sigma : 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  out.box = Box{0.0, s.nx * out.pitch, 0.0, s.hex ? (s.ny - 1) * row + out.pitch : s.ny * out.pitch, false};
  if (s.random) {
    // The hexagonal grid's count, box (hex is set with random) and radii: the grid's
    // draws, its offsets drawn and left unused, so both samples hold the same powders.
    std::vector<double> a(static_cast<std::size_t>(s.nx) * static_cast<std::size_t>(s.ny), s.a0), x, y;
    for (auto& r : a) {
      if (sigma > 0) {
        do r = g(rng);
        while (std::fabs(r - s.a0) > s.truncation * sigma);
      }
      u(rng), u(rng);
    }
    place_at_random(x, y, a, out.box.lx(), out.box.ly(), rng);
    for (std::size_t i = 0; i < a.size(); ++i)
      out.p.add(x[i], y[i], a[i], 0, 0, 0, Group::Free, s.rho, static_cast<std::int64_t>(i));
    return out;
  }
  for (int r = 0; r < s.ny; ++r)
    for (int c = 0; c < s.nx; ++c) {
      double a = s.a0;
      if (sigma > 0) {
        do a = g(rng);
        while (std::fabs(a - s.a0) > s.truncation * sigma);
      }
      const double shift = s.hex && (r % 2) ? 0.5 : 0.0;
      const double x = (c + 0.5 + shift) * out.pitch + j * u(rng);
      const double y = (s.hex ? 0.5 * out.pitch + r * row : (r + 0.5) * out.pitch) + j * u(rng);
      out.p.add(x, y, a, 0, 0, 0, Group::Free, s.rho, static_cast<std::int64_t>(out.p.size()));
    }
  return out;
}

}  // namespace crumble
