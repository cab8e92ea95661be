// Relaxation and fracture (Fig. 2 (2), (3)): the gray layer driven at V_e, free in y
// under a downward pressure, the black layer fixed.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "analysis/run_analysis.hpp"
#include "io/binary_stream.hpp"
#include "protocol/stages/stages.hpp"

namespace crumble {

double begin_shear(StageContext& x, const StageConfig& sc) {
  // The load on the top before: the gray's pressure, or the compression's top wall.
  const double before = x.st.layers ? x.e.rigid.pressure
                                    : (x.e.walls.empty() ? sc.real("pressure") : x.e.walls.back().pressure);
  if (!x.st.layers) x.pick_layers();
  x.st.height = x.sample_height();
  x.st.x0 = x.e.rigid.x_disp;
  x.e.rigid.pressure = sc.real("pressure");
  x.e.rigid.free_y = !sc.flag("hold_height");
  if (!x.e.rigid.free_y) {
    x.e.rigid.vy = 0.0;
    x.log.info("stage {}: the gray layer held at its height (hold_height)", sc.type);
  }
  return before;
}

namespace {
// A change of the gray's velocity by V_e takes t_r = ramp_strain H / V_e (0: at once). At
// once, it sends a shear wave of stress rho c dV down the sample, doubled where it meets
// the fixed black layer.
// Steps at V_e over the strain given by key (unrounded).
double strain_steps(const StageContext& x, const StageConfig& sc, const char* key) {
  return sc.real(key) * x.st.height / (sc.real("velocity") * x.e.set.dt);
}
double ramp_steps(const StageContext& x, const StageConfig& sc) { return strain_steps(x, sc, "ramp_strain"); }
// The gray's pressure goes from the load before the stage to this stage's over
// pressure_ramp of strain at V_e (0: at once, a step that sends a pressure wave down the
// sample, doubled where it meets the fixed black layer: tensile when the load drops).
double pressure_ramp_steps(const StageContext& x, const StageConfig& sc) {
  return strain_steps(x, sc, "pressure_ramp");
}
void ramp_pressure(StageContext& x, const StageConfig& sc, double from) {
  const double P = sc.real("pressure");
  const double n = pressure_ramp_steps(x, sc);
  if (n <= 0) return;
  x.e.rigid.pressure = from + (P - from) * std::min(1.0, static_cast<double>(x.st.stage_step) / n);
}
// The gray's velocity relative to the black layer, and setting it: the gray alone, or
// (boundary.split_drive) both layers at +-v/2, the black always the gray's negative.
double relative_vx(const StageContext& x) {
  return x.ps.flag("boundary.split_drive") ? 2.0 * x.e.rigid.vx : x.e.rigid.vx;
}
void drive(StageContext& x, double v) {
  const bool split = x.ps.flag("boundary.split_drive");
  x.e.rigid.vx = split ? 0.5 * v : v;
  x.e.fixed_vx = split ? -0.5 * v : 0.0;
}
double slew(const StageContext& x, const StageConfig& sc, double target) {
  const double n = ramp_steps(x, sc);
  if (n <= 0) return target;
  const double dv = sc.real("velocity") / n, v = relative_vx(x);
  return std::clamp(target, v - dv, v + dv);
}
}  // namespace

void RelaxStage::begin(StageContext& x, const StageConfig& sc) {
  p_from_ = begin_shear(x, sc);
  const double V = sc.real("velocity"), A = sc.real("gamma0") * x.st.height;
  // Ramped, each turn takes 2 t_r instead of no time, and the stage ends on the path.
  const double turns = std::ceil(2.0 * sc.real("cycles") - 0.5);
  x.st.stage_total = static_cast<std::int64_t>(
      std::llround(sc.real("cycles") * 4.0 * A / (V * x.e.set.dt) + std::max(0.0, turns) * ramp_steps(x, sc)));
  path_ = 0.0;
  x.log.info("stage relax: triangle wave at V_e = {:g} m/s to strain +-{:g} (+-{:.4g} m of H = {:.4g} m), {:g} cycles "
             "= {} steps, P_0 = {}{:g} N/m{}",
             V, sc.real("gamma0"), A, x.st.height, sc.real("cycles"), x.st.stage_total,
             sc.real("pressure_ramp") > 0
                 ? fmt::format("{:g} N/m over strain {:g} ({:.0f} steps) to ", p_from_, sc.real("pressure_ramp"),
                               pressure_ramp_steps(x, sc))
                 : "",
             sc.real("pressure"),
             sc.real("ramp_strain") > 0
                 ? fmt::format("; velocity changes of V_e take strain {:g} ({:.0f} steps), each turn stops at the corner", sc.real("ramp_strain"),
                               ramp_steps(x, sc))
                 : "");
}

void RelaxStage::before_step(StageContext& x, const StageConfig& sc) {
  // Triangle wave in displacement: +V to +A, -V to -A, +V back to 0, per cycle, read at
  // the path travelled so far (4A per cycle).
  const double V = sc.real("velocity"), A = sc.real("gamma0") * x.st.height;
  ramp_pressure(x, sc, p_from_);
  const double n = ramp_steps(x, sc);
  if (n <= 0) {  // at once: the path is V dt per step
    const double s = std::fmod(static_cast<double>(x.st.stage_step) * V * x.e.set.dt, 4.0 * A);
    drive(x, (s < A || s >= 3.0 * A) ? V : -V);
    return;
  }
  // Ramped: each turn starts its stopping distance V t_r / 2 before the corner, so the
  // gray stops at +-A and the legs keep their length.
  if (path_ < 0) path_ = static_cast<double>(x.st.stage_step) * V * x.e.set.dt;  // from a format-4 checkpoint
  const double s = std::fmod(path_ + 0.5 * V * n * x.e.set.dt, 4.0 * A);
  drive(x, slew(x, sc, (s < A || s >= 3.0 * A) ? V : -V));
}

void RelaxStage::after_step(StageContext& x, const StageConfig&) { path_ += std::fabs(relative_vx(x)) * x.e.set.dt; }

bool RelaxStage::done(StageContext& x, const StageConfig& sc, std::string& reason) {
  if (ramp_steps(x, sc) > 0) {
    if (path_ < sc.real("cycles") * 4.0 * sc.real("gamma0") * x.st.height) return false;
  } else if (x.st.stage_step < x.st.stage_total) {
    return false;
  }
  reason = fmt::format("{:g} cycles done", sc.real("cycles"));
  return true;
}

void RelaxStage::save(BinaryWriter& w) const {
  w.put(path_);
  w.put(p_from_);
}

void RelaxStage::load(BinaryReader& r, std::uint32_t version) {
  path_ = version >= 5 ? r.get<double>() : -1.0;
  p_from_ = version >= 5 ? r.get<double>() : 0.0;  // format 4 had no pressure ramp
}

void RelaxStage::end(StageContext& x, const StageConfig&) {
  // S_f (eq. 4) over the whole sample: V = width x height of the packing.
  double area = 0.0;
  for (const double a : x.e.p.radius) area += M_PI * a * a;
  const double V = x.e.box.lx() * x.sample_height();
  x.st.free_area = (V - area) / V;
  x.st.coordination = 2.0 * static_cast<double>(x.e.touching) / static_cast<double>(x.e.p.size());
  // Crystalline order: a free powder in a hexagonal crystal touches 6 others.
  const auto counts = x.e.contact_counts();
  std::size_t six = 0, nfree = 0;
  for (std::size_t i = 0; i < counts.size(); ++i)
    if (x.e.p.group_of(i) == Group::Free) {
      ++nfree;
      six += counts[i] >= 6 ? 1 : 0;
    }
  x.st.six_fraction = nfree ? static_cast<double>(six) / static_cast<double>(nfree) : 0.0;
  x.log.info("after relaxation: S_f = {:.5f}, mean coordination {:.3f}, {:.3f} of the free powders with >= 6 contacts",
             x.st.free_area, x.st.coordination, x.st.six_fraction);
}

std::string RelaxStage::progress(const StageContext& x) const { return fmt::format("strain {:.4f}", x.strain()); }

namespace {
// Steps of the fracture stage per `strain` of shear (strain = gray displacement / H).
std::int64_t steps_per(const StageContext& x, const StageConfig& sc, double strain) {
  return std::max<std::int64_t>(1, std::llround(strain * x.st.height / (sc.real("velocity") * x.e.set.dt)));
}
std::int64_t saturation_window(const StageConfig& sc) {
  return std::max<std::int64_t>(1, std::llround(sc.real("saturation_strain") / sc.real("saturation_every")));
}
}  // namespace

void FractureStage::begin(StageContext& x, const StageConfig& sc) {
  p_from_ = begin_shear(x, sc);
  const double V = sc.real("velocity");
  x.st.initial = x.e.touching_pairs();
  peak_ = win_sum_ = 0.0;
  win_n_ = 0;
  below_since_ = -1.0;
  counts_.clear();
  x.st.peak_strain = x.st.fractured_strain = x.st.saturated_strain = -1.0;
  x.st.stage_total = static_cast<std::int64_t>(std::llround(sc.real("max_strain") * x.st.height / (V * x.e.set.dt)));
  const std::string end = sc.text("end");
  x.log.info("stage fracture: V_e = {:g} m/s{}, P_1 = {}{:g} N/m, H = {:.4g} m, {} initial contacts; fractured when "
             "the shear force stays below {:g} of its peak over strain {:g}; saturated when the crack powders grow by at "
             "most {:g} over strain {:g} (counted every {:g}); stops {}{}at strain {:g}",
             V,
             sc.real("ramp_strain") > 0
                 ? fmt::format(" reached from {:g} m/s at V_e per strain {:g}", relative_vx(x), sc.real("ramp_strain"))
                 : "",
             sc.real("pressure_ramp") > 0
                 ? fmt::format("{:g} N/m over strain {:g} ({:.0f} steps) to ", p_from_, sc.real("pressure_ramp"),
                               pressure_ramp_steps(x, sc))
                 : "",
             sc.real("pressure"), x.st.height, x.st.initial.size(), sc.real("drop_fraction"),
             sc.real("hold_strain"), sc.real("saturation_growth"), sc.real("saturation_strain"),
             sc.real("saturation_every"),
             end == "drop" ? "when fractured, or " : end == "saturation" ? "when saturated, or "
                           : end == "drop_or_saturation" ? "when fractured or saturated, or " : "",
             end == "strain" ? "only " : "", sc.real("max_strain"));
}

void FractureStage::before_step(StageContext& x, const StageConfig& sc) {
  ramp_pressure(x, sc, p_from_);
  drive(x, slew(x, sc, sc.real("velocity")));
}

void FractureStage::after_step(StageContext& x, const StageConfig& sc) {
  if (x.st.stage_step % steps_per(x, sc, sc.real("saturation_every")) == 0) count_cracks(x, sc);
  // The sample resists the gray layer's motion: shear force = -f_x on gray.
  win_sum_ += -x.e.rigid.fx;
  if (++win_n_ < sc.integer("window")) return;
  const double mean = win_sum_ / static_cast<double>(win_n_);
  win_sum_ = 0.0;
  win_n_ = 0;
  if (mean > peak_) {
    peak_ = mean;
    x.st.peak_strain = x.strain();
  }
  if (peak_ > 0 && mean < sc.real("drop_fraction") * peak_) {
    if (below_since_ < 0) below_since_ = x.strain();
  } else {
    below_since_ = -1.0;
  }
}

void FractureStage::count_cracks(StageContext& x, const StageConfig& sc) {
  // The kept crack powders as the analysis finds them (section 4); saturated at the
  // first count that grew by at most saturation_growth of itself over the window.
  const int lost = static_cast<int>(x.ps.integer("analysis.lost_contacts"));
  const int min_cluster = static_cast<int>(x.ps.integer("analysis.min_cluster"));
  const auto c = static_cast<double>(find_run_cracks(x.e.p, x.e.box, x.st.initial, x.e.touching_pairs(), lost,
                                                     min_cluster).n_kept);
  const std::int64_t now = x.st.stage_step, back = saturation_window(sc) * steps_per(x, sc, sc.real("saturation_every"));
  counts_.emplace_back(now, c);
  for (const auto& [step, before] : counts_)
    if (step == now - back && x.st.saturated_strain < 0 && c > 0 && c - before <= sc.real("saturation_growth") * c) {
      x.st.saturated_strain = x.strain();
      saturated_growth_ = c - before;
    }
}

bool FractureStage::done(StageContext& x, const StageConfig& sc, std::string& reason) {
  if (x.st.stage_step == 0 && counts_.empty()) count_cracks(x, sc);
  const std::string end = sc.text("end");
  if (below_since_ >= 0 && x.strain() - below_since_ >= sc.real("hold_strain")) {
    if (x.st.fractured_strain < 0) x.st.fractured_strain = x.strain();
    if (end == "drop" || end == "drop_or_saturation") {
      reason = fmt::format("fractured: shear force below {:g} of its peak {:.4g} N since strain {:.4g}",
                           sc.real("drop_fraction"), peak_, below_since_);
      return true;
    }
  }
  if (x.st.saturated_strain >= 0 && (end == "saturation" || end == "drop_or_saturation")) {
    reason = fmt::format("saturated: {:g} crack powders, {:g} more than at strain {:g} earlier (at most {:g} of them)",
                         counts_.back().second, saturated_growth_, sc.real("saturation_strain"),
                         sc.real("saturation_growth"));
    return true;
  }
  if (x.st.stage_step >= x.st.stage_total) {
    reason = fmt::format("strain limit {:g} reached (peak shear force {:.4g} N)", sc.real("max_strain"), peak_);
    return true;
  }
  return false;
}

std::string FractureStage::progress(const StageContext& x) const { return fmt::format("strain {:.4f}", x.strain()); }

std::int64_t FractureStage::analyze_every(const StageContext& x, const StageConfig& sc) const {
  const double every = x.ps.real("analysis.progress_strain");
  if (every <= 0) return 0;
  return steps_per(x, sc, every);
}

void FractureStage::save(BinaryWriter& w) const {
  w.put(peak_);
  w.put(win_sum_);
  w.put(win_n_);
  w.put(below_since_);
  w.put_vec(counts_);
  w.put(saturated_growth_);
  w.put(p_from_);
}

void FractureStage::load(BinaryReader& r, std::uint32_t version) {
  peak_ = r.get<double>();
  win_sum_ = r.get<double>();
  win_n_ = r.get<std::int64_t>();
  below_since_ = r.get<double>();
  counts_.clear();
  saturated_growth_ = 0.0;
  if (version >= 4) {
    r.get_vec(counts_);
    saturated_growth_ = r.get<double>();
  }
  p_from_ = version >= 5 ? r.get<double>() : 0.0;  // format 4 had no pressure ramp
}

}  // namespace crumble
