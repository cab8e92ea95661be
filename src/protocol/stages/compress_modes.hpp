#pragma once
// How the compression stage squeezes the sample (stage.compress.mode, Fig. 2 (1): "the
// powders are uniformly compressed with pressure P_e"): one class per reading, each in
// its own file, listed in compress_modes.cpp. The stage (compress_stage.cpp) owns the
// walls' setup, the rest criterion and the time limit; a mode moves the top (and the
// sides) and may add a load of its own to the rest criterion.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/binary_stream.hpp"
#include "protocol/stage.hpp"
#include "walls/flat_wall.hpp"

namespace crumble {

class CompressMode {
 public:
  virtual ~CompressMode() = default;
  // At the stage's start, after the closing walls exist (top = the upper one).
  virtual void begin(StageContext& x, const StageConfig& sc, FlatWall& top) = 0;
  // The top's speed limit [m/s]: the automatic time limit lets the top cross the height
  // twice at it.
  virtual double top_speed(const StageConfig& sc, const FlatWall& top) const = 0;
  // The log's words after "P_e = ... N/m" (how the top moves), and after the rest rule.
  virtual std::string describe(const StageContext& x, const StageConfig& sc, const FlatWall& top, double H0) const = 0;
  virtual std::string rest_words(const StageConfig&) const { return {}; }
  virtual void before_step(StageContext&, const StageConfig&) {}
  // before_step moves free powders (Stage::moves_powders).
  virtual bool moves_powders() const { return false; }
  // Rest criterion: window_load(steps) is the mean of the mode's own load over P_e
  // (1: none) over the window's steps, and starts a new window. The mode sums it in
  // before_step, every step: sampled only at the checks, a load that alternates from
  // step to step (the velocity rule's chatter) would be aliased by their stride.
  virtual double window_load(double /*steps*/) { return 1.0; }
  virtual std::string rest_note(double /*load*/) const { return {}; }
  virtual std::string end_note(const StageContext&) const { return {}; }
  virtual std::string progress_note() const { return {}; }
  // The remap modes: their rate per pressure error, times g (stage.compress.settle_gain).
  virtual void set_gain(double /*g*/) {}
  // Checkpoint: the state after the mode's id (format 5: four doubles for every mode so
  // far; format 4 had the affine rate only).
  virtual void save(BinaryWriter& w) const = 0;
  virtual void load(BinaryReader& r, std::uint32_t version) = 0;
};

// The mode called name (one of registered_compress_modes(), whose position is the id
// that checkpoints store), or a runtime_error naming the known ones.
std::unique_ptr<CompressMode> make_compress_mode(const std::string& name);
std::unique_ptr<CompressMode> make_compress_mode(std::uint8_t id);
std::uint8_t compress_mode_id(const std::string& name);
std::vector<std::string> registered_compress_modes();

// The modes (compress_piston.cpp, compress_affine.cpp, compress_isotropic.cpp).
std::unique_ptr<CompressMode> make_piston_mode();
std::unique_ptr<CompressMode> make_affine_mode();
std::unique_ptr<CompressMode> make_isotropic_mode();

}  // namespace crumble
