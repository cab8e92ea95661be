// stage.compress.mode = "isotropic": as "affine", and the periodic width L shrinks too,
// every x remapped (x -> x_lo + (x - x_lo)(1 - rate_x dt)), rate_x driven by the
// horizontal pressure P_xx = W_xx / (L H) from the contact virial W_xx = sum l_x F_x
// (contacts only: the kinetic part is negligible near rest). No front, and the
// horizontal gaps of the grid close as well as the vertical ones. At rest also needs
// the window's mean P_xx within rest_pressure_tol of P_e: the mean over every step, as
// under the velocity rule P_xx can alternate from step to step (0.5 and 1.44 of P_e
// at a 16 x 16 grid's rest), which the checks' even stride alone would see as 0.5.
#include <algorithm>

#include <fmt/format.h>

#include "core/reduce.hpp"
#include "protocol/stages/compress_affine.hpp"

namespace crumble {

namespace {
double pxx_over_pe(const StageContext& x) {
  const auto& e = x.e;
  const double H = e.walls.back().y - e.walls.front().y;
  return e.contact_virial()[0] / (e.box.lx() * H * e.walls.back().pressure);
}

class IsotropicMode : public AffineMode {
 public:
  std::string rest_words(const StageConfig& sc) const override {
    return sc.text("rest_criterion") == "motion" ? " and P_xx too" : "";
  }
  double window_load(double steps) override {
    const double v = pxx_sum_ / steps;
    pxx_sum_ = 0.0;
    return v;
  }
  std::string rest_note(double load) const override { return fmt::format(", mean P_xx {:.4g} of P_e", load); }
  std::string end_note(const StageContext& x) const override {
    return fmt::format("; width {:.5g} m, P_xx {:.4g} of P_e", x.e.box.lx(), pxx_over_pe(x));
  }
  std::string progress_note() const override { return pxx_ >= 0 ? fmt::format(", P_xx/P_e {:.3g}", pxx_) : ""; }

 protected:
  const char* speed_words() const override { return "top and side speed"; }
  std::string size_words(const StageContext& x) const override { return fmt::format(", L0 = {:.4g} m", x.e.box.lx()); }
  void remap_sides(StageContext& x, const StageConfig& sc, bool touch) override {
    // The remap keeps every periodic image an image: x + L maps to x' + L'.
    auto& e = x.e;
    auto& p = e.p;
    const double L = e.box.lx(), xlo = e.box.xlo;
    pxx_ = pxx_over_pe(x);
    pxx_sum_ += pxx_;  // the rest window's mean, over every step (window_load)
    rate_x_ = (touch ? sc.real("affine_speed") / L : sc.real("rate_max")) * std::clamp(gain_ * (1.0 - pxx_), -1.0, 1.0);
    const double sxr = 1.0 - rate_x_ * e.set.dt;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > parallel_min)
    for (std::size_t i = 0; i < n; ++i) p.x[i] = xlo + (p.x[i] - xlo) * sxr;
    e.box.xhi = xlo + L * sxr;
  }
};
}  // namespace

std::unique_ptr<CompressMode> make_isotropic_mode() { return std::make_unique<IsotropicMode>(); }

}  // namespace crumble
