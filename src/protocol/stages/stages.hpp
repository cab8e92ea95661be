#pragma once
// The stage types of the registry (protocol/stage_registry.cpp).
#include <vector>

#include "analysis/rigidity.hpp"
#include "protocol/stage.hpp"
#include "protocol/stages/compress_modes.hpp"

namespace crumble {

// Free flight for stage.free.duration.
class FreeStage : public Stage {
 public:
  void begin(StageContext& x, const StageConfig& sc) override;
  bool done(StageContext& x, const StageConfig& sc, std::string& reason) override;
  bool writes_timeseries() const override { return false; }
};

// Fig. 2 (1): the powders compressed under P_e until at rest, in a mode of
// compress_modes.cpp (a piston, or homogeneously: every y, or every x and y, remapped).
class CompressStage : public Stage {
 public:
  void begin(StageContext& x, const StageConfig& sc) override;
  void before_step(StageContext& x, const StageConfig& sc) override;
  bool done(StageContext& x, const StageConfig& sc, std::string& reason) override;
  void end(StageContext& x, const StageConfig& sc) override;
  std::string progress(const StageContext& x) const override;
  bool ends_before_total(const StageConfig&) const override { return true; }  // at rest, before the time limit
  bool moves_powders() const override {
    return (mode_ != nullptr && mode_->moves_powders()) || settle_ == Settle::Isotropic;
  }
  void save(BinaryWriter& w) const override;
  void load(BinaryReader& r, std::uint32_t version) override;

 private:
  bool motion_sample(StageContext& x, const StageConfig& sc, std::string& reason);
  bool at_rest(StageContext& x, const StageConfig& sc, std::string& reason);
  // stage.compress.settle: at the first rest without adhesion, adhesion comes on and the
  // rest criterion starts again (in the compression's mode, or in the isotropic one).
  void start_settle(StageContext& x, const StageConfig& sc, const std::string& why);
  void set_settle_chi(StageContext& x, const StageConfig& sc);
  double settle_ramp_time(const StageConfig& sc) const;
  std::int64_t time_limit_steps(const StageContext& x, const StageConfig& sc) const;
  void restart_window(const StageContext& x);
  enum class Settle : std::uint8_t { None = 0, Mode = 1, Isotropic = 2 };
  Settle settle_ = Settle::None;
  bool settling_ = false;               // in the settle phase (adhesion on)
  std::int64_t settle_step_ = 0;        // stage step at which it began
  double settle_f_ = -1.0;              // chi's share set last (the ramp), -1: none yet
  double settle_gain_ = 1.0;            // stage.compress.settle_gain, kept for a resumed settle
  double settle_ramp_ = -1.0;           // the ramp's time in s (auto: set at the settle's start), -1: the config's
  std::uint8_t mode_id_ = 0;            // position in registered_compress_modes() of the mode now
  std::unique_ptr<CompressMode> mode_;  // how the top (and the sides) move
  // Motion criterion: positions averaged over a window (sampled every check_every steps),
  // by powder id; a powder moves if its mean position moved by more than rest_speed x
  // window since the previous window.
  std::vector<double> mx_, my_;    // previous window's mean position [m]
  std::vector<double> sx_, sy_;    // this window's sums of (position - previous mean) [m]
  double wall_mean_ = 0.0, wall_sum_ = 0.0, force_sum_ = 0.0;  // force_sum_: wall force / (P_e width)
  std::int64_t samples_ = 0;       // samples in this window
  std::int64_t windows_ = 0;       // windows completed
  double movers_ = -1.0;           // last check: fraction of powders moving, wall's mean speed [m/s]
  double wall_speed_ = -1.0;
};

// Gray layer sheared under a pressure: what relaxation and fracture share. Returns the
// load on the top before the stage (the gray's pressure, or the compression wall's).
double begin_shear(StageContext& x, const StageConfig& sc);

// Fig. 2 (2): triangle wave of the gray layer at V_e to strain +-gamma_0 under P_0.
class RelaxStage : public Stage {
 public:
  void begin(StageContext& x, const StageConfig& sc) override;
  void before_step(StageContext& x, const StageConfig& sc) override;
  void after_step(StageContext& x, const StageConfig& sc) override;
  bool done(StageContext& x, const StageConfig& sc, std::string& reason) override;
  void end(StageContext& x, const StageConfig& sc) override;
  std::string progress(const StageContext& x) const override;
  void save(BinaryWriter& w) const override;
  void load(BinaryReader& r, std::uint32_t version) override;

 private:
  double path_ = 0.0;  // gray's path length so far, sum of |v_x| dt [m] (< 0: not known yet)
  double p_from_ = 0.0;  // load on the top before the stage [N/m] (pressure_ramp)
};

// Fig. 2 (3): the gray layer slides at V_e under P_1 until the material is fractured.
class FractureStage : public Stage {
 public:
  void begin(StageContext& x, const StageConfig& sc) override;
  void before_step(StageContext& x, const StageConfig& sc) override;
  void after_step(StageContext& x, const StageConfig& sc) override;
  bool done(StageContext& x, const StageConfig& sc, std::string& reason) override;
  std::string progress(const StageContext& x) const override;
  bool analyze_at_end() const override { return true; }
  // Fractured or saturated before max_strain, unless the end is the strain alone.
  bool ends_before_total(const StageConfig& sc) const override { return sc.text("end") != "strain"; }
  std::int64_t analyze_every(const StageContext& x, const StageConfig& sc) const override;
  PositionsById* window_start() override { return &window_; }
  const PositionsById* at_peak() const override { return &at_peak_; }
  double shear_modulus() const override { return modulus_.slope(); }
  void save(BinaryWriter& w) const override;
  void load(BinaryReader& r, std::uint32_t version) override;

 private:
  PositionsById window_, at_peak_;  // the last progress row's positions; those at the peak
  SlopeSums modulus_;  // shear force per width against strain, every step up to analysis.modulus_strain
  double peak_ = 0.0, win_sum_ = 0.0;  // peak of the windowed shear force; running window sum [N]
  std::int64_t win_n_ = 0;
  double below_since_ = -1.0;          // strain at which the shear force fell below the drop level
  // (stage step, kept crack powders) every saturation_every of strain; the growth at saturation.
  std::vector<std::pair<std::int64_t, double>> counts_;
  double saturated_growth_ = 0.0;
  double p_from_ = 0.0;  // load on the top before the stage [N/m] (pressure_ramp)
  void count_cracks(StageContext& x, const StageConfig& sc);
};

}  // namespace crumble
