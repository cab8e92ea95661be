// Fig. 2 (2), relaxation: the gray layer driven in a triangle wave at V_e to strain
// +-gamma_0 under P_0, the black layer fixed.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/binary_stream.hpp"
#include "protocol/stages/shear.hpp"

namespace crumble {

void RelaxStage::begin(StageContext& x, const StageConfig& sc) {
  p_from_ = begin_shear(x, sc);
  if (x.ps.text("analysis.crack_reference") == "relax") x.st.initial = x.e.touching_pairs();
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

}  // namespace crumble
