#pragma once
// The paper's numerical experiment (section 3, Fig. 2) as a sequence of stages with
// end criteria, restartable bit for bit from checkpoints.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/parameters.hpp"
#include "integrate/engine.hpp"
#include "io/log.hpp"

namespace crumble {

using IdPair = std::pair<std::int64_t, std::int64_t>;

struct StageRecord {
  std::string type;
  std::int64_t steps = 0;
  double sim_time = 0.0;
  double wall_seconds = 0.0;
  std::string end_reason;
};

// Everything besides the engine that a resumed run needs to continue exactly.
struct ExperimentState {
  std::int32_t stage = 0;          // index into ParamSet::stages
  bool begun = false;              // current stage's begin() done
  std::int64_t stage_step = 0;     // steps done in the current stage
  std::int64_t stage_total = 0;    // planned steps (0: open-ended)
  double stage_wall = 0.0;         // wall seconds spent in the current stage so far
  bool layers = false;             // black/gray picked
  double height = 0.0;             // sample height H at the start of the stage [m]
  double x0 = 0.0;                 // gray displacement at the start of the stage [m]
  // fracture bookkeeping
  double peak = 0.0, win_sum = 0.0;
  std::int64_t win_n = 0;
  double below_since = -1.0;       // strain at which the shear force fell below the drop level
  std::vector<IdPair> initial;     // contacts at the start of fracture
  double free_area = -1.0;         // S_f after relaxation (eq. 4), -1 until known
  double coordination = -1.0;      // mean coordination after relaxation
  double wall_before = 0.0;        // wall seconds of earlier sessions of this run
  std::vector<StageRecord> done;
};

class Experiment {
 public:
  // Fresh run: builds the engine from the config (sample grid or particle file).
  Experiment(const ParamSet& ps, std::string out_dir, Log& log);
  // Resume from out_dir/checkpoint.bin.
  static Experiment resume(const ParamSet& ps, std::string out_dir, Log& log);
  // Loads a named checkpoint of out_dir (e.g. checkpoint_end_fracture.bin), nothing else.
  static Experiment load(const ParamSet& ps, std::string out_dir, const std::string& name, Log& log);
  // Recomputes the crack analysis with the current analysis.* parameters and rewrites
  // summary.json and crack_map.png (for `crumble analyze`).
  void reanalyze();
  // Runs all remaining stages. Returns 0, or 1 after a blow-up (message logged).
  int run();

  Engine& engine() { return e_; }
  const ExperimentState& state() const { return st_; }
  std::string dt_reason;

 private:
  Experiment(const ParamSet& ps, std::string out_dir, Log& log, bool);
  void begin_stage(const StageConfig& sc);
  bool stage_done(const StageConfig& sc, std::string& reason);
  void before_step(const StageConfig& sc);
  void after_step(const StageConfig& sc);
  void end_stage(const StageConfig& sc, const std::string& reason);
  void pick_layers();
  ContactParams stage_contact(const StageConfig& sc) const;
  double strain() const;
  double sample_height() const;
  std::int64_t broken_now(std::vector<std::uint32_t>* per_slot) const;

  void write_checkpoint(const std::string& name);
  void write_snapshot(const std::string& tag);
  void timeseries_row(const StageConfig& sc);
  void write_summary(double wall_total);
  void analyze_and_record();

  const ParamSet& ps_;
  std::string out_;
  Log& log_;
  Engine e_;
  ExperimentState st_;
  std::vector<std::pair<double, std::string>> pvd_;  // (time, file) of snapshots
  std::vector<std::pair<std::string, std::string>> analysis_items_;
};

}  // namespace crumble
