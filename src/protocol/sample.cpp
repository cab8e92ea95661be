#include "protocol/sample.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace crumble {

double max_jitter(const SampleSpec& s) {
  // Two neighbours one pitch apart along (c, d) with |c| + |d| largest approach by
  // j (|c| + |d|) each: 1 on an axis, cos 60 + sin 60 = (1 + sqrt 3) / 2 on a diagonal.
  const double reach = s.hex ? 0.5 * (1.0 + std::sqrt(3.0)) : 1.0;
  return 0.5 * (1.0 - 1.0 / s.spacing) / reach;
}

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
  out.box = Box{0.0, s.nx * out.pitch, 0.0, s.hex ? (s.ny - 1) * row + out.pitch : s.ny * out.pitch, false};
  return out;
}

}  // namespace crumble
