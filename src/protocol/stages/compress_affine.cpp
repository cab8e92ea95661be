// stage.compress.mode = "affine": the box height H shrinks and every free powder's y is
// remapped affinely (y -> y_lo + (y - y_lo)(1 - rate dt)), the rate driven by the
// pressure P on the top wall: rate = (affine_speed / H) clamp(1 - P/P_e, -1, 1), or
// rate_max while no powders touch. The top moves at most at affine_speed: faster, the
// loop outruns the sound crossing of the sample and P overshoots. No compaction front.
#include "protocol/stages/compress_affine.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "core/reduce.hpp"

namespace crumble {

void AffineMode::begin(StageContext&, const StageConfig&, FlatWall& top) {
  top.movable = false;  // the mode moves the top itself
  rate_ = rate_x_ = 0.0;
  pxx_ = -1.0;
  pxx_sum_ = 0.0;
}

double AffineMode::top_speed(const StageConfig& sc, const FlatWall&) const { return sc.real("affine_speed"); }

std::string AffineMode::describe(const StageContext& x, const StageConfig& sc, const FlatWall&, double H0) const {
  return fmt::format(", {} at most {:g} m/s ({:g} 1/s before contact), H0 = {:.4g} m{}", speed_words(),
                     sc.real("affine_speed"), sc.real("rate_max"), H0, size_words(x));
}

void AffineMode::before_step(StageContext& x, const StageConfig& sc) {
  auto& e = x.e;
  FlatWall& hi = e.walls.back();
  const double ylo = e.walls.front().y;
  const double Pe = hi.pressure, P = hi.contact_force / e.box.lx();
  const double H = hi.y - ylo;
  const bool touch = e.touching != 0;
  rate_ = (touch ? sc.real("affine_speed") / H : sc.real("rate_max")) * std::clamp(gain_ * (1.0 - P / Pe), -1.0, 1.0);
  const double s = 1.0 - rate_ * e.set.dt;
  remap_sides(x, sc, touch);
  auto& p = e.p;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t i = 0; i < n; ++i)
    if (p.group_of(i) == Group::Free) p.y[i] = ylo + (p.y[i] - ylo) * s;
  hi.vy = -rate_ * (hi.y - ylo);  // for the wall contact's damping
  hi.y = ylo + (hi.y - ylo) * s;
}

void AffineMode::save(BinaryWriter& w) const {
  w.put(rate_);
  w.put(rate_x_);
  w.put(pxx_);
  w.put(pxx_sum_);
}

void AffineMode::load(BinaryReader& r, std::uint32_t version) {
  rate_ = r.get<double>();
  if (version < 5) return;  // format 4: the vertical rate only
  rate_x_ = r.get<double>();
  pxx_ = r.get<double>();
  pxx_sum_ = r.get<double>();
}

std::unique_ptr<CompressMode> make_affine_mode() { return std::make_unique<AffineMode>(); }

}  // namespace crumble
