// Fig. 2 (3), fracture: the gray layer slides at V_e under P_1 until the material is
// fractured (the shear force drops) or its cracks saturate, the black layer fixed.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "analysis/run_analysis.hpp"
#include "io/binary_stream.hpp"
#include "protocol/stages/shear.hpp"

namespace crumble {

namespace {
// Steps of the fracture stage per `strain` of shear (strain = gray displacement / H).
std::int64_t steps_per(const StageContext& x, const StageConfig& sc, double strain) {
  return std::max<std::int64_t>(1, std::llround(shear_steps(x, sc, strain)));
}
std::int64_t saturation_window(const StageConfig& sc) {
  return std::max<std::int64_t>(1, std::llround(sc.real("saturation_strain") / sc.real("saturation_every")));
}
}  // namespace

void FractureStage::begin(StageContext& x, const StageConfig& sc) {
  p_from_ = begin_shear(x, sc);
  const double V = sc.real("velocity");
  // The crack powders' initial network (analysis.crack_reference): this stage's start,
  // unless the relaxation recorded its own.
  const bool from_relax = x.ps.text("analysis.crack_reference") == "relax" && !x.st.initial.empty();
  if (!from_relax) x.st.initial = x.e.touching_pairs();
  peak_ = win_sum_ = 0.0;
  win_n_ = 0;
  below_since_ = -1.0;
  counts_.clear();
  window_ = at_peak_ = PositionsById{};
  modulus_ = SlopeSums{};
  x.st.peak_strain = x.st.fractured_strain = x.st.saturated_strain = -1.0;
  x.st.stage_total = static_cast<std::int64_t>(std::llround(strain_steps(x, sc, "max_strain")));
  const std::string end = sc.text("end");
  x.log.info("stage fracture: V_e = {:g} m/s{}, P_1 = {}{:g} N/m, H = {:.4g} m, {} initial contacts (at the start of {}); fractured when "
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
             sc.real("pressure"), x.st.height, x.st.initial.size(), from_relax ? "the relaxation" : "this stage",
             sc.real("drop_fraction"),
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
  // The shear modulus: every step's stress (force per width) over the first part of the strain.
  if (x.strain() <= x.ps.real("analysis.modulus_strain")) modulus_.add(x.strain(), -x.e.rigid.fx / x.e.box.lx());
  if (++win_n_ < sc.integer("window")) return;
  const double mean = win_sum_ / static_cast<double>(win_n_);
  win_sum_ = 0.0;
  win_n_ = 0;
  if (mean > peak_) {
    peak_ = mean;
    x.st.peak_strain = x.strain();
    at_peak_.take(x.e.p, x.e.box.lx());  // the end of the pre-peak window of the non-affine motion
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
  for (const PositionsById* q : {&window_, &at_peak_}) {
    w.put_vec(q->x);
    w.put_vec(q->y);
    w.put(q->lx);
  }
  for (const double v : {modulus_.n, modulus_.sx, modulus_.sy, modulus_.sxx, modulus_.sxy}) w.put(v);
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
  window_ = at_peak_ = PositionsById{};  // before format 6: the motion's windows start anew
  if (version >= 6)
    for (PositionsById* q : {&window_, &at_peak_}) {
      r.get_vec(q->x);
      r.get_vec(q->y);
      q->lx = r.get<double>();
      if (q->x.size() != q->y.size()) throw std::runtime_error("inconsistent content: reference positions");
    }
  modulus_ = SlopeSums{};
  if (version >= 6)
    for (double* v : {&modulus_.n, &modulus_.sx, &modulus_.sy, &modulus_.sxx, &modulus_.sxy}) *v = r.get<double>();
}

}  // namespace crumble
