#pragma once
// The paper's numerical experiment (section 3, Fig. 2) as a sequence of stages with
// end criteria, restartable bit for bit from checkpoints.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/parameters.hpp"
#include "analysis/nonaffine.hpp"
#include "analysis/packing_measures.hpp"
#include "analysis/prefracture_damage.hpp"
#include "analysis/run_analysis.hpp"
#include "integrate/engine.hpp"
#include "io/log.hpp"
#include "protocol/stage.hpp"

namespace crumble {

// summary.json's keys of the motion and rigidity of the analysed stage: D2_min over the
// relaxation, before the shear-force peak and over the fracture (d2min_W_mean, _median,
// _p95, _rearranging, _corr_length), and the shear moduli of both stages' starts.
std::vector<std::string> motion_keys();
// The keys of those that `crumble analyze` cannot recompute (the positions at the peak
// and the fracture modulus's sums live in the running stage only): it carries them over
// from the run's summary.json.
std::vector<std::string> carried_motion_keys();

class Experiment {
 public:
  // Fresh run: builds the engine from the config (sample grid or particle file).
  Experiment(const ParamSet& ps, std::string out_dir, Log& log);
  // Resume from out_dir/NAME (checkpoint.bin, or checkpoint.prev.bin, the one before it).
  static Experiment resume(const ParamSet& ps, std::string out_dir, Log& log, const std::string& name = "checkpoint.bin");
  // Loads a named checkpoint of out_dir (e.g. checkpoint_end_fracture.bin), nothing else:
  // no file is written. Throws CheckpointError (io/checkpoint.hpp) naming the file and
  // what is wrong with it: damaged, truncated, foreign, newer format, or content that
  // does not fit the config (other stages).
  static Experiment load(const ParamSet& ps, std::string out_dir, const std::string& name, Log& log);
  // The same from the file's bytes (`name` for messages).
  static Experiment decode(const ParamSet& ps, std::string out_dir, const std::vector<char>& file,
                           const std::string& name, Log& log);
  // Recomputes the crack analysis with the current analysis.* parameters and rewrites
  // summary.json and crack_map.png (for `crumble analyze`).
  void reanalyze();
  // Replaces the crack analysis's initial contact network (id pairs, sorted), e.g. with
  // the one at the start of another stage (`crumble analyze --set analysis.crack_reference=...`).
  void set_initial_contacts(std::vector<IdPair> initial) { st_.initial = std::move(initial); }
  // The damage before the fracture of the packing (p, box) the fracture starts from:
  // summary.json's prefracture_*, the log (a warning above analysis.prefracture_warn) and
  // crack_map_relax.png. A run calls it at the fracture's start; `crumble analyze` with
  // the compression's and the relaxation's end checkpoints.
  void record_prefracture_damage(const PrefractureDamage& d, const Particles& p, const Box& box);
  // summary.json values (JSON text) kept by reanalyze() for the keys it cannot recompute
  // (carried_motion_keys()).
  void carry_items(std::vector<std::pair<std::string, std::string>> items) { carried_ = std::move(items); }
  // Runs the remaining stages, or at most max_steps steps of them (>= 0), after which a
  // later call goes on exactly where this one stopped. Returns 0, or 1 after a blow-up
  // (message logged), or 128 + signal after a stop request (core/stop_request.hpp): the
  // current step is finished and written to checkpoint.bin first. one_stage: stop at the
  // end of the current stage.
  int run(std::int64_t max_steps = -1, bool one_stage = false);
  // All stages done.
  bool finished() const { return st_.stage >= static_cast<std::int32_t>(ps_.stages.size()); }

  Engine& engine() { return e_; }
  const ExperimentState& state() const { return st_; }
  // (time, file relative to the run directory) of the snapshots written so far.
  const std::vector<std::pair<double, std::string>>& snapshots() const { return pvd_; }
  std::string dt_reason;

 private:
  Experiment(const ParamSet& ps, std::string out_dir, Log& log, bool);
  void begin_stage(const StageConfig& sc);
  void end_stage(const StageConfig& sc, const std::string& reason);
  ContactParams stage_contact(const StageConfig& sc) const;
  StageContext context() { return StageContext{e_, st_, ps_, log_}; }
  std::int64_t broken_now(std::vector<std::uint32_t>* per_slot) const;

  void write_checkpoint(const std::string& name);
  void write_snapshot(const std::string& tag);
  void write_pvd() const;  // snapshots.pvd from pvd_
  void timeseries_row(const StageConfig& sc);
  void write_summary(double wall_total);
  void analyze_and_record();
  // Crack analysis of the current state (map PNG written unless map_path is empty).
  RunAnalysis analyze_now(const std::string& map_path) const;
  void progress_row();  // a row of fracture_progress.csv (and a crack map if asked)
  // The packing measures (analysis/packing_measures.hpp) of the state at the start of the
  // analysed (fracture) stage, with the crack powders of `a`; nullopt when that state is
  // neither in memory nor in the run directory (the end checkpoint of the stage before).
  std::optional<PackingReport> measure_start_packing(const RunAnalysis& a) const;
  // The state at the start of the analysed stage: in memory, or the end checkpoint of the
  // stage before it (nullopt when neither); `name` gets that checkpoint's name.
  std::optional<std::pair<Particles, Box>> start_state(std::string* name) const;
  // D2_min (analysis/nonaffine.hpp) from `from` to `to` (the same powders by id).
  NonaffineResult motion_between(const PositionsById& from, const Particles& to, const Box& box) const;
  // The motion and rigidity keys (motion_keys()) into analysis_items_, and their log line.
  void record_motion();

  const ParamSet& ps_;
  std::string out_;
  Log& log_;
  Engine e_;
  ExperimentState st_;
  std::unique_ptr<Stage> stage_;  // the current stage, while one runs
  std::vector<std::pair<double, std::string>> pvd_;  // (time, file) of snapshots
  std::vector<std::pair<std::string, std::string>> analysis_items_;
  std::vector<std::pair<std::string, std::string>> carried_;  // carry_items()
  // The carried JSON text of key, or `otherwise` when it was not carried.
  std::string carried_or(const std::string& key, std::string otherwise) const;
  // The powders when the analysed stage began in this session (not in checkpoints: a
  // resumed run reads them from the previous stage's end checkpoint instead).
  std::optional<std::pair<Particles, Box>> start_packing_;
  PositionsById relax_start_;  // the powders when a relaxation began in this session (else its checkpoint)
  bool announced_ = false;  // time step and size logged by this session's first run()
  std::uint64_t ts_rows_ = 0;  // rows written to timeseries.csv (kept in checkpoints)
  std::uint64_t progress_rows_ = 0;  // ... and to fracture_progress.csv
};

}  // namespace crumble
