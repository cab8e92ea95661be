// Fig. 2 (1): "the powders are uniformly compressed with pressure P_e".
//   piston: a flat top wall of given mass pushed by P_e x width (a compaction front
//           runs down the sample from the wall);
//   affine: the box height H shrinks and every free powder's y is remapped affinely
//           (y -> y_lo + (y - y_lo)(1 - rate dt)), the rate driven by the pressure P on
//           the top wall: rate = (affine_speed / H) clamp(1 - P/P_e, -1, 1), or rate_max
//           while no powders touch. The top moves at most at affine_speed: faster, the
//           loop outruns the sound crossing of the sample and P overshoots.
//   isotropic: as affine, and the periodic width L shrinks too, every x remapped
//           (x -> x_lo + (x - x_lo)(1 - rate_x dt)), rate_x driven by the horizontal
//           pressure P_xx = W_xx / (L H) from the contact virial W_xx = sum l_x F_x
//           (contacts only: the kinetic part is negligible near rest). No front, and the
//           horizontal gaps of the grid close as well as the vertical ones.
// At rest: either the packing and the wall stop moving over a check window (sees rest
// through the time-step chatter of the velocity branch rule), or the kinetic energy
// per powder and the wall speed fall below thresholds.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/reduce.hpp"
#include "io/binary_stream.hpp"
#include "protocol/stages/stages.hpp"

namespace crumble {

void CompressStage::begin(StageContext& x, const StageConfig& sc) {
  auto& e = x.e;
  const double a0 = 0.5 * x.mean_diameter();
  const double row_mass = static_cast<double>(x.ps.integer("sample.nx")) * (4.0 / 3.0) * M_PI *
                          x.ps.real("material.rho") * a0 * a0 * a0;
  e.walls = closing_walls(e.box.ylo, e.box.yhi);
  FlatWall& hi = e.walls.back();
  const std::string mode = sc.text("mode");
  mode_ = mode == "isotropic" ? Mode::Isotropic : mode == "affine" ? Mode::Affine : Mode::Piston;
  const bool remap = mode_ != Mode::Piston;
  hi.movable = !remap;  // affine, isotropic: the stage moves the wall itself
  hi.mass = sc.real("wall_mass") * row_mass;
  hi.pressure = sc.real("pressure");
  hi.vmax = sc.real("wall_vmax");
  rate_ = rate_x_ = 0.0;
  pxx_ = -1.0;
  pxx_sum_ = 0.0;
  const auto& p = e.p;
  mx_.assign(p.size(), 0.0);
  my_.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    mx_[p.id[i]] = p.x[i];
    my_[p.id[i]] = p.y[i];
  }
  sx_.assign(p.size(), 0.0);
  sy_.assign(p.size(), 0.0);
  wall_mean_ = hi.y;
  wall_sum_ = force_sum_ = 0.0;
  samples_ = windows_ = 0;
  const double H0 = hi.y - e.walls.front().y;
  // Auto time limit: a safety net no normal run reaches (the piston crosses the whole
  // height twice at its speed limit, and the affine top at its own).
  const double tmax = sc.is_auto("max_time") ? 2.0 * H0 / (remap ? sc.real("affine_speed") : hi.vmax)
                                             : sc.real("max_time");
  x.st.stage_total = static_cast<std::int64_t>(std::llround(tmax / e.set.dt));
  const std::string rest =
      sc.text("rest_criterion") == "motion"
          ? fmt::format("positions averaged over windows of {:g} s move slower than {:g} m/s (all but {:g} of "
                        "the powders) and the wall slower than {:g} m/s, its mean force within {:g} of P_e",
                        sc.real("rest_window"), sc.real("rest_speed"), sc.real("rest_movers"),
                        sc.real("rest_wall_speed"), sc.real("rest_pressure_tol"))
          : fmt::format("KE/powder < {:g} J and wall speed < {:g} m/s", sc.real("rest_ke"), sc.real("rest_wall_speed"));
  if (remap)
    x.log.info("stage compress ({}): P_e = {:g} N/m, {} at most {:g} m/s ({:g} 1/s before contact), H0 = "
               "{:.4g} m{}; at rest when {}{}; at most {:.4g} s",
               mode, hi.pressure, mode_ == Mode::Isotropic ? "top and side speed" : "top speed",
               sc.real("affine_speed"), sc.real("rate_max"), H0,
               mode_ == Mode::Isotropic ? fmt::format(", L0 = {:.4g} m", e.box.lx()) : "", rest,
               mode_ == Mode::Isotropic && sc.text("rest_criterion") == "motion" ? " and P_xx too" : "", tmax);
  else
    x.log.info("stage compress (piston): P_e = {:g} N/m on a wall of {:.4g} kg (speed limit {:g} m/s); at rest when "
               "{}; at most {:.4g} s",
               hi.pressure, hi.mass, hi.vmax, rest, tmax);
}

double CompressStage::pxx_over_pe(const StageContext& x) const {
  const auto& e = x.e;
  const double H = e.walls.back().y - e.walls.front().y;
  return e.contact_virial()[0] / (e.box.lx() * H * e.walls.back().pressure);
}

void CompressStage::before_step(StageContext& x, const StageConfig& sc) {
  if (mode_ == Mode::Piston) return;
  auto& e = x.e;
  FlatWall& hi = e.walls.back();
  const double ylo = e.walls.front().y;
  const double Pe = hi.pressure, P = hi.contact_force / e.box.lx();
  const double H = hi.y - ylo;
  const bool touch = e.touching != 0;
  rate_ = (touch ? sc.real("affine_speed") / H : sc.real("rate_max")) * std::clamp(1.0 - P / Pe, -1.0, 1.0);
  const double s = 1.0 - rate_ * e.set.dt;
  auto& p = e.p;
  if (mode_ == Mode::Isotropic) {
    // The remap keeps every periodic image an image: x + L maps to x' + L'.
    const double L = e.box.lx(), xlo = e.box.xlo;
    pxx_ = pxx_over_pe(x);
    rate_x_ = (touch ? sc.real("affine_speed") / L : sc.real("rate_max")) * std::clamp(1.0 - pxx_, -1.0, 1.0);
    const double sxr = 1.0 - rate_x_ * e.set.dt;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > parallel_min)
    for (std::size_t i = 0; i < n; ++i) p.x[i] = xlo + (p.x[i] - xlo) * sxr;
    e.box.xhi = xlo + L * sxr;
  }
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n > parallel_min)
  for (std::size_t i = 0; i < n; ++i)
    if (p.group_of(i) == Group::Free) p.y[i] = ylo + (p.y[i] - ylo) * s;
  hi.vy = -rate_ * (hi.y - ylo);  // for the wall contact's damping
  hi.y = ylo + (hi.y - ylo) * s;
}

bool CompressStage::done(StageContext& x, const StageConfig& sc, std::string& reason) {
  auto& e = x.e;
  const auto k = x.st.stage_step;
  const FlatWall& hi = e.walls.back();
  if (k > 0 && k % sc.integer("check_every") == 0) {
    const double vw_now = std::fabs(hi.vy);
    if (sc.text("rest_criterion") == "energy") {
      const double ke = e.kinetic_energy() / static_cast<double>(e.p.size());
      if (ke < sc.real("rest_ke") && vw_now < sc.real("rest_wall_speed")) {
        reason = fmt::format("at rest: KE/powder {:.3g} J < {:g}, wall speed {:.3g} m/s < {:g}", ke,
                             sc.real("rest_ke"), vw_now, sc.real("rest_wall_speed"));
        return true;
      }
    } else if (motion_sample(x, sc, reason)) {
      return true;
    }
  }
  if (k >= x.st.stage_total) {
    reason = fmt::format("time limit {:.4g} s reached before rest", static_cast<double>(x.st.stage_total) * e.set.dt);
    return true;
  }
  return false;
}

bool CompressStage::motion_sample(StageContext& x, const StageConfig& sc, std::string& reason) {
  auto& e = x.e;
  const auto& p = e.p;
  const FlatWall& hi = e.walls.back();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto id = static_cast<std::size_t>(p.id[i]);
    double dx = p.x[i] - mx_[id];
    dx += e.box.image_shift_x(dx);
    sx_[id] += dx;
    sy_[id] += p.y[i] - my_[id];
  }
  wall_sum_ += hi.y - wall_mean_;
  force_sum_ += hi.contact_force / (hi.pressure * e.box.lx());
  if (mode_ == Mode::Isotropic) pxx_sum_ += pxx_over_pe(x);
  const double T = static_cast<double>(sc.integer("check_every")) * e.set.dt;
  if (static_cast<double>(++samples_) * T < sc.real("rest_window")) return false;
  // Window done: compare its mean positions with the previous window's. Rattlers
  // (fewer than 2 contacts now: no part of the force network) are not counted; without
  // adhesion they bounce in their cages long after the packing has come to rest.
  const double n = static_cast<double>(samples_), lim = sc.real("rest_speed") * n * T;
  const auto contacts = e.contact_counts();
  std::size_t movers = 0, nfree = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.group_of(i) != Group::Free || contacts[i] < 2) continue;
    const auto id = static_cast<std::size_t>(p.id[i]);
    const double dx = sx_[id] / n, dy = sy_[id] / n;
    if (dx * dx + dy * dy > lim * lim) ++movers;
    ++nfree;
  }
  for (std::size_t id = 0; id < mx_.size(); ++id) {
    mx_[id] += sx_[id] / n;
    my_[id] += sy_[id] / n;
    sx_[id] = sy_[id] = 0.0;
  }
  const double vw = std::fabs(wall_sum_ / n) / (n * T);
  wall_mean_ += wall_sum_ / n;
  const double load = force_sum_ / n;  // mean wall force over P_e x width
  const double load_x = mode_ == Mode::Isotropic ? pxx_sum_ / n : 1.0;
  wall_sum_ = force_sum_ = pxx_sum_ = 0.0;
  samples_ = 0;
  ++windows_;
  movers_ = static_cast<double>(movers) / static_cast<double>(std::max<std::size_t>(nfree, 1));
  wall_speed_ = vw;
  const double tol = sc.real("rest_pressure_tol");
  const bool loaded = std::fabs(load - 1.0) < tol && std::fabs(load_x - 1.0) < tol;  // the packing bears P_e
  if (windows_ >= 2 && loaded && movers_ <= sc.real("rest_movers") && vw < sc.real("rest_wall_speed")) {
    reason = fmt::format("at rest: {} of {} powders and the wall ({:.3g} m/s) moved on average slower than {:g} m/s "
                         "over the last {:.3g} s; mean wall force {:.4g} of P_e{}",
                         movers, nfree, vw, sc.real("rest_speed"), n * T, load,
                         mode_ == Mode::Isotropic ? fmt::format(", mean P_xx {:.4g} of P_e", load_x) : "");
    return true;
  }
  return false;
}

void CompressStage::end(StageContext& x, const StageConfig&) {
  const FlatWall& hi = x.e.walls.back();
  x.log.info("after compression: packing height {:.5g} m, wall at {:.5g} m with {:.4g} of P_e on it, {} contacts{}",
             x.sample_height(), hi.y, hi.contact_force / (hi.pressure * x.e.box.lx()), x.e.touching,
             mode_ == Mode::Isotropic
                 ? fmt::format("; width {:.5g} m, P_xx {:.4g} of P_e", x.e.box.lx(), pxx_over_pe(x))
                 : "");
}

std::string CompressStage::progress(const StageContext& x) const {
  const FlatWall& hi = x.e.walls.back();
  std::string s = fmt::format("P/P_e {:.3g}", hi.contact_force / (hi.pressure * x.e.box.lx()));
  if (mode_ == Mode::Isotropic && pxx_ >= 0) s += fmt::format(", P_xx/P_e {:.3g}", pxx_);
  if (movers_ >= 0) s += fmt::format(", moving {:.2g}, wall {:.2g} m/s", movers_, wall_speed_);
  return s;
}

void CompressStage::save(BinaryWriter& w) const {
  w.put(static_cast<std::uint8_t>(mode_));
  w.put(rate_);
  w.put(rate_x_);
  w.put(pxx_);
  w.put(pxx_sum_);
  for (const auto* v : {&mx_, &my_, &sx_, &sy_}) w.put_vec(*v);
  w.put(wall_mean_);
  w.put(wall_sum_);
  w.put(force_sum_);
  w.put(samples_);
  w.put(windows_);
  w.put(movers_);
  w.put(wall_speed_);
}

void CompressStage::load(BinaryReader& r, std::uint32_t version) {
  if (version >= 5) {
    mode_ = r.get_enum(Mode::Isotropic);
    rate_ = r.get<double>();
    rate_x_ = r.get<double>();
    pxx_ = r.get<double>();
    pxx_sum_ = r.get<double>();
  } else {  // format 4: a flag, affine or piston
    mode_ = r.get_bool() ? Mode::Affine : Mode::Piston;
    rate_ = r.get<double>();
  }
  for (auto* v : {&mx_, &my_, &sx_, &sy_}) r.get_vec(*v);
  wall_mean_ = r.get<double>();
  wall_sum_ = r.get<double>();
  force_sum_ = r.get<double>();
  samples_ = r.get<std::int64_t>();
  windows_ = r.get<std::int64_t>();
  movers_ = r.get<double>();
  wall_speed_ = r.get<double>();
}

}  // namespace crumble
