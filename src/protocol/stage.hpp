#pragma once
// One stage of the experiment (Fig. 2): what it does at its start, around every step,
// when it is done and at its end, and the state a checkpoint must keep. Each stage type
// is one file in protocol/stages/ and one line in stage_registry.cpp; its parameters
// are the "stage.TYPE.*" keys of the parameter table.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/parameters.hpp"
#include "integrate/engine.hpp"
#include "io/log.hpp"

namespace crumble {

class BinaryWriter;
class BinaryReader;
using IdPair = std::pair<std::int64_t, std::int64_t>;

struct StageRecord {
  std::string type;
  std::int64_t steps = 0;
  double sim_time = 0.0;
  double wall_seconds = 0.0;
  std::string end_reason;
  std::int64_t rebuilds = -1;  // neighbour-list rebuilds in the stage (-1: not recorded, checkpoints before format 4)
};

// The powders' positions by id: a reference state of the non-affine motion
// (analysis/nonaffine.hpp), with the periodic width then.
struct PositionsById {
  std::vector<double> x, y;
  double lx = 0.0;
  bool empty() const { return x.empty(); }
  void take(const Particles& p, double width);
};

// What the stages share and a resumed run needs besides the engine and the stage's own state.
struct ExperimentState {
  std::int32_t stage = 0;          // index into ParamSet::stages
  bool begun = false;              // current stage's begin() done
  std::int64_t stage_step = 0;     // steps done in the current stage
  std::int64_t stage_total = 0;    // planned steps (0: open-ended); the progress bar's 100%
  double stage_wall = 0.0;         // wall seconds spent in the current stage so far
  bool layers = false;             // black/gray picked
  double height = 0.0;             // sample height H at the start of the stage [m]
  double x0 = 0.0;                 // gray displacement at the start of the stage [m]
  std::vector<IdPair> initial;     // contacts at the start of fracture (or relax: analysis.crack_reference)
  double free_area = -1.0;         // S_f after relaxation (eq. 4), -1 until known
  double coordination = -1.0;      // mean coordination after relaxation
  double six_fraction = -1.0;      // free powders with >= 6 contacts after relaxation (hexagonal order)
  double wall_before = 0.0;        // wall seconds of earlier sessions of this run
  double peak_strain = -1.0;       // fracture: strain at the windowed shear force's peak, -1 until known
  double fractured_strain = -1.0;  // fracture: strain at which the drop criterion first held, -1 if never
  std::int64_t rebuilds_before = 0;  // the engine's rebuild count when the current stage began (-1: unknown)
  double saturated_strain = -1.0;  // fracture: strain at which the crack powders first saturated, -1 if never
  // The network the compression formed (id pairs): taken when adhesion first acts on the
  // packing (the settle's start) or when the layers are picked; the damage before the
  // fracture is what of it is gone when the fracture begins (analysis/prefracture_damage).
  std::vector<IdPair> formed;
  std::int64_t prefracture_formed = -1, prefracture_lost = -1;  // -1 until the fracture begins
  double prefracture_damaged = -1.0;  // share of the free powders that lost a contact, -1 until known
  std::vector<StageRecord> done;
};

// The run as a stage sees it.
struct StageContext {
  Engine& e;
  ExperimentState& st;
  const ParamSet& ps;
  Log& log;

  double mean_diameter() const;
  // Height of the packing: highest top minus lowest bottom of the powders [m].
  double sample_height() const;
  // Shear strain: gray displacement since the stage began over H (section 3).
  double strain() const;
  // Black (fixed) and gray (rigid) layers: centres within boundary.layer mean
  // diameters of the lowest / highest centre. Removes the walls.
  void pick_layers();
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual void begin(StageContext& x, const StageConfig& sc) = 0;
  virtual void before_step(StageContext&, const StageConfig&) {}
  virtual void after_step(StageContext&, const StageConfig&) {}
  virtual bool done(StageContext& x, const StageConfig& sc, std::string& reason) = 0;
  virtual void end(StageContext&, const StageConfig&) {}
  // A few words for the progress line (e.g. the strain).
  virtual std::string progress(const StageContext&) const { return {}; }
  // stage_total is a limit that a normal run ends before (rest, fracture): the progress
  // line then gives the time to the limit as an upper bound, not as an ETA.
  virtual bool ends_before_total(const StageConfig&) const { return false; }
  virtual bool writes_timeseries() const { return true; }
  // before_step or after_step sets free powders' positions or velocities: the engine then
  // takes no step ahead (Engine::step's look-ahead, time.look_ahead).
  virtual bool moves_powders() const { return false; }
  // The crack analysis runs when this stage ends (fracture).
  virtual bool analyze_at_end() const { return false; }
  // ... and every this many steps of the stage (0: never), rows of fracture_progress.csv.
  virtual std::int64_t analyze_every(const StageContext&, const StageConfig&) const { return 0; }
  // The positions the next progress row's non-affine motion starts from (fracture: the
  // last row's), and those at the shear-force peak; nullptr when the stage keeps none.
  virtual PositionsById* window_start() { return nullptr; }
  virtual const PositionsById* at_peak() const { return nullptr; }
  // The shear modulus of the stage's start measured live (fracture), NaN if none.
  virtual double shear_modulus() const { return std::numeric_limits<double>::quiet_NaN(); }
  virtual void save(BinaryWriter&) const {}
  virtual void load(BinaryReader&, std::uint32_t /*checkpoint format version*/) {}
};

// The registry (stage_registry.cpp): a new stage for each type name.
std::unique_ptr<Stage> make_stage(const std::string& type);
std::vector<std::string> registered_stage_types();

}  // namespace crumble
