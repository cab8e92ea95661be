#include "protocol/validate.hpp"

#include <cmath>

#include <fmt/format.h>

namespace crumble {

void validate_case(const ParamSet& ps) {
  if (ps.stages.empty()) throw ConfigError("no [[stage]] given; nothing to run");
  const auto nx = ps.integer("sample.nx"), ny = ps.integer("sample.ny");
  const bool grid = nx > 0;
  const bool file = !ps.text("particles.file").empty();
  if (grid && file) throw ConfigError("give either [sample] nx, ny or particles.file, not both");
  if (!grid && !file) throw ConfigError("no powders: set sample.nx and sample.ny (the paper's grid) or particles.file");
  if (grid) {
    if (nx < 3 || ny < 3)
      throw ConfigError(fmt::format("sample.nx = {}, sample.ny = {}: the grid needs at least 3 x 3 powders", nx, ny));
    if (ps.real("sample.delta") * ps.real("sample.truncation") >= 100.0)
      throw ConfigError(fmt::format("sample.delta = {} with sample.truncation = {} allows radii <= 0; need delta * "
                                    "truncation < 100",
                                    ps.real("sample.delta"), ps.real("sample.truncation")));
  }
  bool has_layers = false;
  for (const auto& st : ps.stages) {
    if (st.type == "compress" && !grid)
      throw ConfigError("stage 'compress' needs the paper's grid sample: set sample.nx and sample.ny");
    if (st.type == "relax" || st.type == "fracture") has_layers = true;
  }
  if (has_layers) {
    if (!grid) throw ConfigError("stages 'relax' and 'fracture' need the grid sample (sample.nx, sample.ny)");
    const double layer = ps.real("boundary.layer");
    // After compression the rows stay about one mean diameter apart or less.
    if (static_cast<double>(ny) < 2.0 * layer + 3.0)
      throw ConfigError(fmt::format("sample.ny = {} is too small for two boundary layers of boundary.layer = {} mean "
                                    "diameters and a free core: need ny >= {}",
                                    ny, layer, static_cast<int>(std::ceil(2.0 * layer + 3.0))));
  }
}

}  // namespace crumble
