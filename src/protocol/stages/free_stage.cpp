#include <cmath>

#include "protocol/stages/stages.hpp"

namespace crumble {

void FreeStage::begin(StageContext& x, const StageConfig& sc) {
  x.st.stage_total = static_cast<std::int64_t>(std::llround(sc.real("duration") / x.e.set.dt));
  x.log.info("stage free: {:.6g} s = {} steps of {:.6g} s", sc.real("duration"), x.st.stage_total, x.e.set.dt);
}

bool FreeStage::done(StageContext& x, const StageConfig&, std::string& reason) {
  if (x.st.stage_step < x.st.stage_total) return false;
  reason = "duration reached";
  return true;
}

}  // namespace crumble
