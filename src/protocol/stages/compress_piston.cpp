// stage.compress.mode = "piston": a flat top wall of given mass pushed by P_e x width; a
// compaction front runs down the sample from the wall (the integrator moves the wall).
#include <fmt/format.h>

#include "protocol/stages/compress_modes.hpp"

namespace crumble {

namespace {
class PistonMode : public CompressMode {
 public:
  void begin(StageContext&, const StageConfig&, FlatWall& top) override { top.movable = true; }
  double top_speed(const StageConfig&, const FlatWall& top) const override { return top.vmax; }
  std::string describe(const StageContext&, const StageConfig&, const FlatWall& top, double) const override {
    return fmt::format(" on a wall of {:.4g} kg (speed limit {:g} m/s)", top.mass, top.vmax);
  }
  // No state of its own; format 5 keeps the remap modes' four values for every mode.
  void save(BinaryWriter& w) const override {
    for (const double v : {0.0, 0.0, -1.0, 0.0}) w.put(v);
  }
  void load(BinaryReader& r, std::uint32_t version) override {
    for (int k = 0; k < (version >= 5 ? 4 : 1); ++k) r.get<double>();
  }
};
}  // namespace

std::unique_ptr<CompressMode> make_piston_mode() { return std::make_unique<PistonMode>(); }

}  // namespace crumble
