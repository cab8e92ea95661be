#pragma once
// stage.compress.mode = "affine" (compress_affine.cpp), and the base of "isotropic"
// (compress_isotropic.cpp), which also remaps the sides.
#include "protocol/stages/compress_modes.hpp"

namespace crumble {

class AffineMode : public CompressMode {
 public:
  void begin(StageContext& x, const StageConfig& sc, FlatWall& top) override;
  double top_speed(const StageConfig& sc, const FlatWall& top) const override;
  std::string describe(const StageContext& x, const StageConfig& sc, const FlatWall& top, double H0) const override;
  void before_step(StageContext& x, const StageConfig& sc) override;
  bool moves_powders() const override { return true; }  // the remap
  void save(BinaryWriter& w) const override;
  void load(BinaryReader& r, std::uint32_t version) override;
  void set_gain(double g) override { gain_ = g; }

 protected:
  // Isotropic: the horizontal remap, before the vertical one (touch: powders in contact).
  virtual void remap_sides(StageContext&, const StageConfig&, bool /*touch*/) {}
  virtual const char* speed_words() const { return "top speed"; }
  virtual std::string size_words(const StageContext&) const { return {}; }
  double rate_ = 0.0;    // vertical compression rate, > 0 compresses [1/s]
  double rate_x_ = 0.0;  // isotropic: horizontal compression rate [1/s]
  double pxx_ = -1.0;    // isotropic: last P_xx / P_e (contact virial; < 0: none yet)
  double pxx_sum_ = 0.0; // isotropic: this rest window's sum of P_xx / P_e over its steps
  double gain_ = 1.0;    // the rates' factor on the pressure error (the settle's is lower)
};

}  // namespace crumble
