// Fig. 2 (1): "the powders are uniformly compressed with pressure P_e" until at rest.
// How the top (and the sides) move is the mode's (stage.compress.mode, compress_modes.cpp:
// piston, affine, isotropic); this file sets up the walls, the time limit and the rest
// criterion. At rest: either the packing and the wall stop moving over a check window
// (sees rest through the time-step chatter of the velocity branch rule), or the kinetic
// energy per powder and the wall speed fall below thresholds. With stage.compress.settle,
// the first rest (no adhesion) switches adhesion on under P_e and waits for rest again:
// the contacts below d0 pull their powders together (section 2), and the packing shrinks
// under the load instead of cracking in the next stage.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/binary_stream.hpp"
#include "protocol/setup.hpp"
#include "protocol/stages/stages.hpp"

namespace crumble {

void CompressStage::begin(StageContext& x, const StageConfig& sc) {
  auto& e = x.e;
  const double a0 = 0.5 * x.mean_diameter();
  const double row_mass = static_cast<double>(x.ps.integer("sample.nx")) * (4.0 / 3.0) * M_PI *
                          x.ps.real("material.rho") * a0 * a0 * a0;
  e.walls = closing_walls(e.box.ylo, e.box.yhi);
  FlatWall& hi = e.walls.back();
  mode_id_ = compress_mode_id(sc.text("mode"));
  mode_ = make_compress_mode(mode_id_);
  hi.mass = sc.real("wall_mass") * row_mass;
  hi.pressure = sc.real("pressure");
  hi.vmax = sc.real("wall_vmax");
  mode_->begin(x, sc, hi);
  const std::string settle = sc.text("settle");
  settle_ = settle == "mode" ? Settle::Mode : settle == "isotropic" ? Settle::Isotropic : Settle::None;
  // Nothing to settle: adhesion already acts while compressing, or there is none.
  const char* skip = settle_ == Settle::None             ? nullptr
                     : sc.flag("adhesion")               ? "stage.compress.adhesion = true"
                     : x.ps.real("contact.chi") <= 0.0   ? "contact.chi = 0"
                                                         : nullptr;
  if (skip != nullptr) settle_ = Settle::None;
  settling_ = false;
  settle_step_ = 0;
  settle_f_ = -1.0;
  settle_ramp_ = -1.0;
  restart_window(x);
  const double H0 = hi.y - e.walls.front().y;
  x.st.stage_total = time_limit_steps(x, sc);
  const double tmax = static_cast<double>(x.st.stage_total) * e.set.dt;
  const std::string rest =
      sc.text("rest_criterion") == "motion"
          ? fmt::format("positions averaged over windows of {:g} s move slower than {:g} m/s (all but {:g} of "
                        "the powders) and the wall slower than {:g} m/s, its mean force within {:g} of P_e",
                        sc.real("rest_window"), sc.real("rest_speed"), sc.real("rest_movers"),
                        sc.real("rest_wall_speed"), sc.real("rest_pressure_tol"))
          : fmt::format("KE/powder < {:g} J and wall speed < {:g} m/s", sc.real("rest_ke"), sc.real("rest_wall_speed"));
  x.log.info("stage compress ({}): P_e = {:g} N/m{}; at rest when {}{}; at most {:.4g} s{}", sc.text("mode"),
             hi.pressure, mode_->describe(x, sc, hi, H0), rest, mode_->rest_words(sc), tmax,
             settle_ == Settle::None
                 ? (skip != nullptr ? fmt::format("; no settle ({})", skip) : std::string())
                 : fmt::format("; then adhesion on (chi = {:g}%{}) and rest again, {}", x.ps.real("contact.chi"),
                               sc.is_auto("settle_ramp")  ? std::string(", ramped over chi/100 H / (settle_gain affine_speed)")
                               : sc.real("settle_ramp") > 0 ? fmt::format(", ramped over {:g} s", sc.real("settle_ramp"))
                                                            : std::string(),
                               settle_ == Settle::Mode ? "in the compression's mode" : "height and width free (isotropic)"));
}

// Auto time limit: a safety net no normal run reaches (the top crosses the whole height
// twice at its speed limit), for each phase.
std::int64_t CompressStage::time_limit_steps(const StageContext& x, const StageConfig& sc) const {
  const auto& w = x.e.walls;
  const double H = w.back().y - w.front().y;
  const double tmax = sc.is_auto("max_time") ? 2.0 * H / mode_->top_speed(sc, w.back()) : sc.real("max_time");
  return static_cast<std::int64_t>(std::llround(tmax / x.e.set.dt));
}

void CompressStage::restart_window(const StageContext& x) {
  const auto& p = x.e.p;
  mx_.assign(p.size(), 0.0);
  my_.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    mx_[p.id[i]] = p.x[i];
    my_[p.id[i]] = p.y[i];
  }
  sx_.assign(p.size(), 0.0);
  sy_.assign(p.size(), 0.0);
  wall_mean_ = x.e.walls.back().y;
  wall_sum_ = force_sum_ = 0.0;
  samples_ = windows_ = 0;
}

// The ramp's time: fixed at the settle's start (auto: from the height then); a settle
// resumed from a format-6 checkpoint has none kept and takes the config's number.
double CompressStage::settle_ramp_time(const StageConfig& sc) const {
  if (settle_ramp_ >= 0.0) return settle_ramp_;
  return sc.is_auto("settle_ramp") ? 0.0 : sc.real("settle_ramp");
}

void CompressStage::set_settle_chi(StageContext& x, const StageConfig& sc) {
  const double ramp = settle_ramp_time(sc);
  const double t = static_cast<double>(x.st.stage_step - settle_step_) * x.e.set.dt;
  const double f = ramp > 0 ? std::min(1.0, t / ramp) : 1.0;
  if (f == settle_f_) return;
  ContactParams c = contact_params(x.ps);
  c.chi *= f;
  if (!sc.flag("friction")) c.mu = 0.0;
  x.e.set_contact(c);
  settle_f_ = f;
}

void CompressStage::start_settle(StageContext& x, const StageConfig& sc, const std::string& why) {
  auto& e = x.e;
  settling_ = true;
  settle_step_ = x.st.stage_step;
  settle_f_ = -1.0;
  // The network adhesion now acts on (analysis.prefracture_reference = "compression": the
  // stage's end instead, taken when the layers are picked).
  if (x.ps.text("analysis.prefracture_reference") == "adhesion") x.st.formed = e.touching_pairs();
  if (settle_ == Settle::Isotropic && mode_id_ != compress_mode_id("isotropic")) {
    mode_id_ = compress_mode_id("isotropic");
    mode_ = make_compress_mode(mode_id_);
    mode_->begin(x, sc, e.walls.back());
  }
  settle_gain_ = sc.real("settle_gain");
  mode_->set_gain(settle_gain_);
  // auto: the top follows a shrinking of chi % of the height H at its speed cap under
  // the settle's gain (the remap's rate per pressure error, compress_affine.cpp).
  const double H = e.walls.back().y - e.walls.front().y;
  settle_ramp_ = sc.is_auto("settle_ramp")
                     ? 0.01 * x.ps.real("contact.chi") * H / (settle_gain_ * sc.real("affine_speed"))
                     : sc.real("settle_ramp");
  set_settle_chi(x, sc);
  restart_window(x);
  x.st.stage_total = x.st.stage_step + time_limit_steps(x, sc);
  x.log.info("compress: {} without adhesion, {} contacts, width {:.6g} m, height {:.6g} m; adhesion on (chi = {:g}%{}), "
             "{}, until at rest again (at most {:.4g} s more)",
             why, e.touching, e.box.lx(), e.walls.back().y - e.walls.front().y, x.ps.real("contact.chi"),
             settle_ramp_ > 0 ? fmt::format(" over {:.4g} s", settle_ramp_) : std::string(),
             settle_ == Settle::Mode ? "in the compression's mode" : "height and width free (isotropic)",
             static_cast<double>(x.st.stage_total - x.st.stage_step) * e.set.dt);
}

void CompressStage::before_step(StageContext& x, const StageConfig& sc) {
  if (settling_ && settle_f_ < 1.0) set_settle_chi(x, sc);
  mode_->before_step(x, sc);
}

bool CompressStage::at_rest(StageContext& x, const StageConfig& sc, std::string& reason) {
  auto& e = x.e;
  const FlatWall& hi = e.walls.back();
  const double vw_now = std::fabs(hi.vy);
  if (sc.text("rest_criterion") == "energy") {
    const double ke = e.kinetic_energy() / static_cast<double>(e.p.size());
    if (ke < sc.real("rest_ke") && vw_now < sc.real("rest_wall_speed")) {
      reason = fmt::format("at rest: KE/powder {:.3g} J < {:g}, wall speed {:.3g} m/s < {:g}", ke, sc.real("rest_ke"),
                           vw_now, sc.real("rest_wall_speed"));
      return true;
    }
    return false;
  }
  return motion_sample(x, sc, reason);
}

bool CompressStage::done(StageContext& x, const StageConfig& sc, std::string& reason) {
  auto& e = x.e;
  const auto k = x.st.stage_step;
  const bool ramping = settling_ && static_cast<double>(k - settle_step_) * e.set.dt < settle_ramp_time(sc);
  if (k > 0 && k % sc.integer("check_every") == 0 && at_rest(x, sc, reason) && !ramping) {
    if (settle_ == Settle::None || settling_) return true;
    start_settle(x, sc, reason);
    return false;
  }
  if (k >= x.st.stage_total) {
    reason = fmt::format("time limit {:.4g} s reached before rest", static_cast<double>(x.st.stage_total) * e.set.dt);
    const FlatWall& hi = e.walls.back();
    x.log.info("WARNING: the compression{} reached its time limit before rest (top at {:.3g} of P_e{}): {}; "
               "stage.compress.max_time sets the limit, rest_window and rest_pressure_tol the rest",
               settling_ ? "'s settle" : settle_ == Settle::None ? "" : " without adhesion",
               hi.contact_force / (hi.pressure * e.box.lx()), mode_->progress_note(),
               settling_ || settle_ == Settle::None ? "the packing may not bear P_e"
                                                    : "the settle starts from a packing not at rest");
    if (settle_ == Settle::None || settling_) return true;
    start_settle(x, sc, reason);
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
  const double every = static_cast<double>(sc.integer("check_every"));  // steps per sample
  const double T = every * e.set.dt;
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
  const double load_x = mode_->window_load(n * every);  // the window's steps
  wall_sum_ = force_sum_ = 0.0;
  samples_ = 0;
  ++windows_;
  movers_ = static_cast<double>(movers) / static_cast<double>(std::max<std::size_t>(nfree, 1));
  wall_speed_ = vw;
  const double tol = sc.real("rest_pressure_tol");
  const bool loaded = std::fabs(load - 1.0) < tol && std::fabs(load_x - 1.0) < tol;  // the packing bears P_e
  if (windows_ >= 2 && loaded && movers_ <= sc.real("rest_movers") && vw < sc.real("rest_wall_speed")) {
    reason = fmt::format("at rest: {} of {} powders and the wall ({:.3g} m/s) moved on average slower than {:g} m/s "
                         "over the last {:.3g} s; mean wall force {:.4g} of P_e{}",
                         movers, nfree, vw, sc.real("rest_speed"), n * T, load, mode_->rest_note(load_x));
    return true;
  }
  return false;
}

void CompressStage::end(StageContext& x, const StageConfig&) {
  const FlatWall& hi = x.e.walls.back();
  x.log.info("after compression: packing height {:.5g} m, wall at {:.5g} m with {:.4g} of P_e on it, {} contacts{}",
             x.sample_height(), hi.y, hi.contact_force / (hi.pressure * x.e.box.lx()), x.e.touching,
             mode_->end_note(x));
}

std::string CompressStage::progress(const StageContext& x) const {
  const FlatWall& hi = x.e.walls.back();
  std::string s = fmt::format("P/P_e {:.3g}", hi.contact_force / (hi.pressure * x.e.box.lx()));
  s += mode_->progress_note();
  if (movers_ >= 0) s += fmt::format(", moving {:.2g}, wall {:.2g} m/s", movers_, wall_speed_);
  return s;
}

void CompressStage::save(BinaryWriter& w) const {
  w.put(mode_id_);
  mode_->save(w);
  for (const auto* v : {&mx_, &my_, &sx_, &sy_}) w.put_vec(*v);
  w.put(wall_mean_);
  w.put(wall_sum_);
  w.put(force_sum_);
  w.put(samples_);
  w.put(windows_);
  w.put(movers_);
  w.put(wall_speed_);
  w.put(static_cast<std::uint8_t>(settle_));
  w.put(settling_);
  w.put(settle_step_);
  w.put(settle_gain_);
  w.put(settle_ramp_);
}

void CompressStage::load(BinaryReader& r, std::uint32_t version) {
  // Format 5: the mode's id; before, a flag: affine or piston.
  mode_id_ = version >= 5 ? r.get<std::uint8_t>() : compress_mode_id(r.get_bool() ? "affine" : "piston");
  mode_ = make_compress_mode(mode_id_);
  mode_->load(r, version);
  for (auto* v : {&mx_, &my_, &sx_, &sy_}) r.get_vec(*v);
  wall_mean_ = r.get<double>();
  wall_sum_ = r.get<double>();
  force_sum_ = r.get<double>();
  samples_ = r.get<std::int64_t>();
  windows_ = r.get<std::int64_t>();
  movers_ = r.get<double>();
  wall_speed_ = r.get<double>();
  if (version >= 6) {
    settle_ = r.get_enum(Settle::Isotropic);
    settling_ = r.get_bool();
    settle_step_ = r.get<std::int64_t>();
    settle_gain_ = r.get<double>();
    if (settling_) mode_->set_gain(settle_gain_);
  }
  settle_ramp_ = version >= 7 ? r.get<double>() : -1.0;
  settle_f_ = -1.0;  // the ramp sets chi again at the next step (the same value)
}

}  // namespace crumble
