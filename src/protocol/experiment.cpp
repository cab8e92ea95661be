#include "protocol/experiment.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>

#include <fmt/format.h>

#include "analysis/prefracture_damage.hpp"
#include "analysis/rigidity.hpp"
#include "analysis/run_analysis.hpp"
#include "contact/pair_block.hpp"
#include "io/binary_stream.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/csv_header.hpp"
#include "io/json.hpp"
#include "io/progress.hpp"
#include "io/snapshot.hpp"
#include "io/trajectory_csv.hpp"
#include "core/stop_request.hpp"
#include "core/host.hpp"
#include "core/version.hpp"
#include "protocol/sample.hpp"
#include "protocol/setup.hpp"

namespace crumble {

namespace fs = std::filesystem;

namespace {

// Keeps the header and rows whose first field (a step) is <= step: output written after
// the checkpoint we resume from is dropped, so resumed files equal uninterrupted ones.
void truncate_rows_after(const std::string& path, std::int64_t step) {
  std::ifstream in(path);
  if (!in) return;
  std::string line, out;
  bool first = true;
  while (std::getline(in, line)) {
    if (first || std::stoll(line.substr(0, line.find(','))) <= step) out += line + "\n";
    first = false;
  }
  in.close();
  std::ofstream(path, std::ios::trunc) << out;
}

// Keeps the header and the first `rows` rows: timeseries.csv as it was when the
// checkpoint was written (a stage's first row has the step of the previous stage's end,
// so steps alone cannot tell it apart).
void truncate_rows_to(const std::string& path, std::uint64_t rows) {
  std::ifstream in(path);
  if (!in) return;
  std::string line, out;
  for (std::uint64_t k = 0; k <= rows && std::getline(in, line); ++k) out += line + "\n";
  in.close();
  std::ofstream(path, std::ios::trunc) << out;
}

// fracture_progress.csv's columns (an older build's file is widened to them on resume).
const std::string progress_header =
    "step,time,strain,shear_force,broken_contacts,crack_powders_before_cut,crack_powders,crack_clusters,"
    "fractal_dimension,fractal_fit_r2,fragments_min_cluster,largest_fragment_fraction,fractured,"
    "crack_bottom_fraction,crack_top_fraction,d2min_mean,d2min_median,d2min_p95,rearranging_fraction,"
    "d2min_corr_length";

// The statistics of a D2_min window, in the order of their keys and columns.
const char* const motion_stats[] = {"mean", "median", "p95", "rearranging", "corr_length"};
const char* const motion_windows[] = {"relax", "prepeak", "fracture"};
std::vector<double> motion_values(const NonaffineResult& r) {
  return {r.mean, r.median, r.p95, r.rearranging, r.correlation_length};
}
// The non-affine displacement field of a window (analysis/nonaffine.hpp): nonaffine_W_S.
const char* const displacement_stats[] = {"rms", "corr_length", "zero"};
std::vector<double> displacement_values(const NonaffineResult& r) { return {r.u_rms, r.u_corr_length, r.u_zero}; }

// Rows of timeseries.csv of the first run of rows of stage `type`: (strain, shear force).
std::vector<std::pair<double, double>> stage_shear_rows(const std::string& path, const std::string& type) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::pair<double, double>> out;
  if (!std::getline(in, line)) return out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::size_t a = 0;
    for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) f.push_back(line.substr(a, b - a));
    f.push_back(line.substr(a));
    if (f.size() < 8) continue;
    if (f[2] != type) {
      if (!out.empty()) break;
      continue;
    }
    out.emplace_back(std::stod(f[3]), std::stod(f[7]));  // strain, shear_force
  }
  return out;
}

void put_state(BinaryWriter& w, const ExperimentState& s) {
  w.put(s.stage);
  w.put(s.begun);
  w.put(s.stage_step);
  w.put(s.stage_total);
  w.put(s.stage_wall);
  w.put(s.layers);
  w.put(s.height);
  w.put(s.x0);
  w.put_vec(s.initial);
  w.put(s.free_area);
  w.put(s.coordination);
  w.put(s.six_fraction);
  w.put(s.wall_before);
  w.put(s.peak_strain);
  w.put(s.fractured_strain);
  w.put(s.saturated_strain);
  w.put(s.rebuilds_before);
  w.put_vec(s.formed);
  w.put(s.prefracture_formed);
  w.put(s.prefracture_lost);
  w.put(s.prefracture_damaged);
  w.put<std::uint64_t>(s.done.size());
  for (const auto& r : s.done) {
    w.put_str(r.type);
    w.put(r.steps);
    w.put(r.sim_time);
    w.put(r.wall_seconds);
    w.put_str(r.end_reason);
    w.put(r.rebuilds);
  }
}

void get_state(BinaryReader& r, ExperimentState& s, std::uint32_t version) {
  s.stage = r.get<std::int32_t>();
  s.begun = r.get<bool>();
  s.stage_step = r.get<std::int64_t>();
  s.stage_total = r.get<std::int64_t>();
  s.stage_wall = r.get<double>();
  s.layers = r.get<bool>();
  s.height = r.get<double>();
  s.x0 = r.get<double>();
  r.get_vec(s.initial);
  s.free_area = r.get<double>();
  s.coordination = r.get<double>();
  s.six_fraction = r.get<double>();
  s.wall_before = r.get<double>();
  if (version >= 3) {
    s.peak_strain = r.get<double>();
    s.fractured_strain = r.get<double>();
  }
  if (version >= 4) {
    s.saturated_strain = r.get<double>();
    s.rebuilds_before = r.get<std::int64_t>();
  } else {
    s.rebuilds_before = -1;  // unknown: the resumed stage records no rebuild count
  }
  if (version >= 6) {
    r.get_vec(s.formed);
    s.prefracture_formed = r.get<std::int64_t>();
    s.prefracture_lost = r.get<std::int64_t>();
    s.prefracture_damaged = r.get<double>();
  }
  const auto n = r.get<std::uint64_t>();
  if (n > 1024) throw std::runtime_error(fmt::format("inconsistent content: {} stage records", n));
  s.done.resize(n);
  for (auto& d : s.done) {
    d.type = r.get_str();
    d.steps = r.get<std::int64_t>();
    d.sim_time = r.get<double>();
    d.wall_seconds = r.get<double>();
    d.end_reason = r.get_str();
    if (version >= 4) d.rebuilds = r.get<std::int64_t>();
  }
}
}  // namespace

Experiment::Experiment(const ParamSet& ps, std::string out_dir, Log& log, bool) : ps_(ps), out_(std::move(out_dir)), log_(log) {}

Experiment::Experiment(const ParamSet& ps, std::string out_dir, Log& log) : Experiment(ps, std::move(out_dir), log, true) {
  if (ps.integer("sample.nx") > 0) {
    const SampleSpec s = sample_spec(ps);
    Sample smp = make_sample(s);
    e_.p = std::move(smp.p);
    e_.box = smp.box;
    e_.cp = contact_params(ps);
    // Closed in y by two fixed walls at the grid edges until a stage replaces them.
    e_.walls = closing_walls(e_.box.ylo, e_.box.yhi);
    dt_reason = choose_time_step(e_, ps);
    log_.info("sample: {} x {} powders on a {} grid, a0 = {:g} m, Delta = {:g}% (truncated at {:g} sigma), pitch {:.4g} "
              "m, seed {}",
              s.nx, s.ny, s.random ? "random (the hexagonal grid's box)" : s.hex ? "hexagonal" : "square",
              s.a0, s.delta, s.truncation, smp.pitch, s.seed);
  } else {
    dt_reason = setup_file_case(e_, ps);
  }
  e_.init();
}

Experiment Experiment::resume(const ParamSet& ps, std::string out_dir, Log& log, const std::string& name) {
  Experiment x = load(ps, out_dir, name, log);
  truncate_rows_to((fs::path(out_dir) / "timeseries.csv").string(), x.ts_rows_);
  truncate_rows_after((fs::path(out_dir) / "trajectory.csv").string(), x.e_.step_count);
  const std::string progress = (fs::path(out_dir) / "fracture_progress.csv").string();
  truncate_rows_to(progress, x.progress_rows_);
  widen_csv_header(progress, progress_header);  // rows of an older build (a resume or --from) line up
  if (!x.pvd_.empty()) x.write_pvd();  // the snapshots up to the checkpoint
  log.info("resumed at step {} from {} (stage {} of {}, {})", x.e_.step_count, name, x.st_.stage + 1, ps.stages.size(),
           x.st_.begun ? fmt::format("{} steps into it", x.st_.stage_step) : std::string("at its start"));
  return x;
}

Experiment Experiment::load(const ParamSet& ps, std::string out_dir, const std::string& name, Log& log) {
  const std::string path = (fs::path(out_dir) / name).string();
  return decode(ps, std::move(out_dir), read_file(path), path, log);
}

Experiment Experiment::decode(const ParamSet& ps, std::string out_dir, const std::vector<char>& file,
                              const std::string& name, Log& log) {
  std::uint32_t version = 0;
  const auto data = open_checkpoint(file, name, &version);
  Experiment x(ps, std::move(out_dir), log, true);
  try {
    BinaryReader r(data);
    x.e_.load(r);
    get_state(r, x.st_, version);
    // The stages it has done and the one it is in must be those of the config.
    const auto nst = static_cast<std::int32_t>(ps.stages.size());
    if (x.st_.stage < 0 || x.st_.stage > nst || (x.st_.stage == nst && x.st_.begun))
      throw std::runtime_error(fmt::format("stage index {} but the config has {} stages", x.st_.stage, nst));
    if (x.st_.done.size() != static_cast<std::size_t>(x.st_.stage))
      throw std::runtime_error(fmt::format("{} stage records for stage index {}", x.st_.done.size(), x.st_.stage));
    for (std::size_t k = 0; k < x.st_.done.size(); ++k)
      if (x.st_.done[k].type != ps.stages[k].type)
        throw std::runtime_error(fmt::format("stage {} was '{}' but the config says '{}'", k + 1, x.st_.done[k].type,
                                             ps.stages[k].type));
    for (const auto& [a, b] : x.st_.initial)
      if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= x.e_.p.size() || static_cast<std::size_t>(b) >= x.e_.p.size())
        throw std::runtime_error("contact ids out of range");
    if (x.st_.begun) {
      x.stage_ = make_stage(ps.stages.at(static_cast<std::size_t>(x.st_.stage)).type);
      x.stage_->load(r, version);
    }
    const auto npvd = r.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < npvd; ++k) {
      const double t = r.get<double>();
      x.pvd_.emplace_back(t, r.get_str());
    }
    x.ts_rows_ = r.get<std::uint64_t>();
    if (version >= 3) x.progress_rows_ = r.get<std::uint64_t>();
    if (!r.at_end()) throw std::runtime_error("trailing data after the state");
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& err) {
    const std::string what = err.what();
    throw CheckpointError(fmt::format("{}: {}{}", name, what.rfind("inconsistent", 0) == 0 ? "" : "inconsistent content: ",
                                      what));
  }
  x.dt_reason = fmt::format("dt = {:.6g} s (from checkpoint)", x.e_.set.dt);
  return x;
}

void Experiment::write_checkpoint(const std::string& name) {
  BinaryWriter w;
  e_.save(w);
  put_state(w, st_);
  if (st_.begun) stage_->save(w);
  w.put<std::uint64_t>(pvd_.size());
  for (const auto& [t, f] : pvd_) {
    w.put(t);
    w.put_str(f);
  }
  w.put(ts_rows_);
  w.put(progress_rows_);
  // The newest periodic checkpoint keeps the one before it as checkpoint.prev.bin.
  write_file_atomic((fs::path(out_) / name).string(), seal_checkpoint(w.buf),
                    name == "checkpoint.bin" ? (fs::path(out_) / "checkpoint.prev.bin").string() : "");
}

ContactParams Experiment::stage_contact(const StageConfig& sc) const {
  ContactParams c = contact_params(ps_);
  if (sc.values.count("adhesion") && !sc.flag("adhesion")) c.chi = 0.0;
  if (sc.values.count("friction") && !sc.flag("friction")) c.mu = 0.0;
  return c;
}

void Experiment::begin_stage(const StageConfig& sc) {
  st_.stage_step = 0;
  st_.stage_total = 0;
  st_.stage_wall = 0.0;
  st_.rebuilds_before = e_.rebuilds;
  e_.set_contact(stage_contact(sc));
  stage_ = make_stage(sc.type);
  if (stage_->analyze_at_end()) start_packing_.emplace(e_.p, e_.box);  // the packing the stage starts from
  if (sc.type == "relax") relax_start_.take(e_.p, e_.box.lx());  // the non-affine motion's relaxation window
  auto x = context();
  stage_->begin(x, sc);
  if (stage_->analyze_at_end() && !st_.formed.empty())
    record_prefracture_damage(prefracture_damage(e_.p, st_.formed, e_.touching_pairs()), e_.p, e_.box);
}

void Experiment::record_prefracture_damage(const PrefractureDamage& d, const Particles& p, const Box& box) {
  st_.prefracture_formed = static_cast<std::int64_t>(d.formed_contacts);
  st_.prefracture_lost = static_cast<std::int64_t>(d.lost_contacts);
  st_.prefracture_damaged = d.damaged_fraction();
  const double warn = ps_.real("analysis.prefracture_warn");
  log_.info("{}before the fracture: {} of the {} contacts the compression formed are gone; {} of {} free powders "
            "({:.2f}%) lost one{} (crack_map_relax.png)",
            d.damaged_fraction() > warn ? "WARNING: the sample is damaged " : "", d.lost_contacts, d.formed_contacts,
            d.damaged_free, d.free_powders, 100.0 * d.damaged_fraction(),
            d.damaged_fraction() > warn
                ? fmt::format(", above analysis.prefracture_warn = {:g}: the fracture starts from a broken sample "
                              "(docs/fidelity.md, the sample whole before the fracture)",
                              warn)
                : "");
  write_prefracture_map((fs::path(out_) / "crack_map_relax.png").string(), p, box, d,
                        static_cast<int>(ps_.integer("analysis.map_width")),
                        fmt::format("before the fracture: chi = {:g}%, Delta = {:g}%, black: lost a contact",
                                    ps_.real("contact.chi"), ps_.real("sample.delta")));
}

std::int64_t Experiment::broken_now(std::vector<std::uint32_t>* per_slot) const {
  if (st_.initial.empty()) return 0;
  const auto now = e_.touching_pairs();
  std::vector<IdPair> lost;
  std::set_difference(st_.initial.begin(), st_.initial.end(), now.begin(), now.end(), std::back_inserter(lost));
  if (per_slot) {
    std::vector<std::int64_t> slot_of_id(e_.p.size());
    for (std::size_t i = 0; i < e_.p.size(); ++i) slot_of_id[e_.p.id[i]] = static_cast<std::int64_t>(i);
    per_slot->assign(e_.p.size(), 0);
    for (const auto& [a, b] : lost) {
      ++(*per_slot)[slot_of_id[a]];
      ++(*per_slot)[slot_of_id[b]];
    }
  }
  return static_cast<std::int64_t>(lost.size());
}

void Experiment::timeseries_row(const StageConfig& sc) {
  const std::string path = (fs::path(out_) / "timeseries.csv").string();
  const bool fresh = !fs::exists(path);
  std::ofstream f(path, std::ios::app);
  if (fresh)
    f << "step,time,stage,strain,gray_dx,gray_dy,wall_y,shear_force,normal_force,kinetic_energy,contacts,"
         "broken_contacts,coordination\n";
  // The top wall: a piston's, or the one an affine or isotropic compression (or the settle) moves.
  const bool wall = !e_.walls.empty() && (e_.walls.back().movable || sc.type == "compress");
  const double normal = wall ? e_.walls.back().contact_force : e_.rigid.fy;
  const auto ke = e_.kinetic_energy();
  f << fmt::format("{},{:.10g},{},{:.8g},{:.8g},{:.8g},{:.10g},{:.8g},{:.8g},{:.8g},{},{},{:.6g}\n", e_.step_count,
                   e_.time, sc.type, context().strain(), e_.rigid.x_disp - st_.x0, e_.rigid.y_disp,
                   wall ? e_.walls.back().y : NAN, -e_.rigid.fx, normal, ke, e_.touching,
                   stage_ && stage_->analyze_at_end() ? broken_now(nullptr) : 0,
                   2.0 * static_cast<double>(e_.touching) / static_cast<double>(e_.p.size()));
  f.flush();
  if (!f) throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
  ++ts_rows_;
}

void Experiment::write_snapshot(const std::string& tag) {
  const fs::path dir = fs::path(out_) / "snapshots";
  fs::create_directories(dir);
  SnapshotFields f;
  f.contacts = e_.contact_counts();
  broken_now(&f.broken);
  const std::string base = fmt::format("{}_{:09d}", tag, e_.step_count);
  write_vtu((dir / (base + ".vtu")).string(), e_.p, f, e_.time, e_.step_count,
            vtu_format_from(ps_.text("output.vtu_format")));
  write_lammps_dump((dir / (base + ".dump")).string(), e_.p, e_.box, f, e_.step_count);
  pvd_.emplace_back(e_.time, "snapshots/" + base + ".vtu");
  write_pvd();
}

void Experiment::write_pvd() const {
  std::ofstream pvd(fs::path(out_) / "snapshots.pvd");
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, file] : pvd_) pvd << fmt::format("    <DataSet timestep=\"{:.10g}\" file=\"{}\"/>\n", t, file);
  pvd << "  </Collection>\n</VTKFile>\n";
  pvd.flush();
  if (!pvd) throw std::runtime_error(fmt::format("cannot write '{}': {}", (fs::path(out_) / "snapshots.pvd").string(),
                                                 std::strerror(errno)));
}

void Experiment::end_stage(const StageConfig& sc, const std::string& reason) {
  StageRecord r{sc.type, st_.stage_step, st_.stage_step * e_.set.dt, st_.stage_wall, reason,
                st_.rebuilds_before >= 0 ? e_.rebuilds - st_.rebuilds_before : -1};
  log_.info("stage {} ended: {} after {} steps ({:.6g} s simulated, {:.1f} s wall, {})", r.type, reason, r.steps,
            r.sim_time, r.wall_seconds,
            r.rebuilds >= 0 ? fmt::format("{} list rebuilds", r.rebuilds) : "list rebuilds not recorded");
  st_.done.push_back(r);
  auto x = context();
  stage_->end(x, sc);
  // The last progress row at the stage's end, unless one was just written.
  const std::int64_t every = stage_->analyze_every(x, sc);
  if (every > 0 && st_.stage_step % every != 0) progress_row();
  if (stage_->analyze_at_end()) analyze_and_record();
  write_snapshot("end_" + sc.type);
}

RunAnalysis Experiment::analyze_now(const std::string& map_path) const {
  RunAnalysisOptions o;
  o.lost_contacts = static_cast<int>(ps_.integer("analysis.lost_contacts"));
  o.min_cluster = static_cast<int>(ps_.integer("analysis.min_cluster"));
  o.map_width = static_cast<int>(ps_.integer("analysis.map_width"));
  o.box_min_size = ps_.real("analysis.box_min_size");
  o.box_min_occupancy = ps_.real("analysis.box_min_occupancy");
  o.map_path = map_path;
  o.title = fmt::format("chi = {:g}%, Delta = {:g}%, {} powders", ps_.real("contact.chi"), ps_.real("sample.delta"),
                        e_.p.size());
  return analyze_fracture(e_.p, e_.box, st_.initial, e_.touching_pairs(), o);
}

void Experiment::analyze_and_record() {
  const RunAnalysis a = analyze_now((fs::path(out_) / "crack_map.png").string());
  analysis_items_ = a.json_items();
  log_.info("cracks: {} of {} initial contacts broken; {} crack powders in {} clusters (>= {}), D_f = {}{}",
            a.broken_contacts, a.initial_contacts, a.cracks.n_kept, a.cracks.cluster_sizes.size(), a.min_cluster,
            a.has_fractal ? fmt::format("{:.3f}", a.boxes.fractal_dimension) : "n/a",
            a.has_fractal ? fmt::format(" (R^2 {:.4f})", a.boxes.r2) : "");
  record_motion();
  const auto m = measure_start_packing(a);
  for (const auto& k : packing_keys()) analysis_items_.emplace_back(k, m ? json_num(m->value(k)) : "null");
  if (!m) return;
  log_.info(
      "packing at the start of fracture: psi_6 {:.3f} global, {:.3f} local, {:.3f} crystalline, g_6 decay "
      "length {:.3g} diameters; local free area {:.4f} +- {:.4f}, {:.3f} large holes, {:.4f} at the crack "
      "powders (rank correlation {:.3f})",
      m->value("psi6_global"), m->value("psi6_local"), m->value("crystalline_fraction"), m->value("g6_decay_length"),
      m->value("local_free_area_mean"), m->value("local_free_area_sd"), m->value("large_hole_fraction"),
      m->value("crack_local_free_area_mean"), m->value("local_free_area_crack_rank_corr"));
  log_.info("rigidity at the start of fracture: {:.3f} contacts per free powder, {:.3f} without the rattlers "
            "(fewer than {} contacts, {:.3f} of them), z_iso = {:g} ({}), excess {:.3f}",
            m->value("free_coordination"), m->value("backbone_coordination"), ps_.integer("analysis.rattler_contacts"),
            m->value("rattler_fraction"), m->value("isostatic_coordination"),
            m->value("isostatic_coordination") < 3.5 ? "frictional discs, d + 1" : "frictionless discs, 2 d",
            m->value("coordination_excess"));
}

std::optional<std::pair<Particles, Box>> Experiment::start_state(std::string* name) const {
  if (start_packing_) return start_packing_;
  // The end checkpoint of the stage before the analysed one holds that state.
  name->clear();
  for (std::size_t k = 1; k < ps_.stages.size() && name->empty(); ++k)
    if (make_stage(ps_.stages[k].type)->analyze_at_end()) *name = "checkpoint_end_" + ps_.stages[k - 1].type + ".bin";
  if (name->empty() || !fs::exists(fs::path(out_) / *name)) return std::nullopt;
  Log quiet;
  quiet.quiet = true;
  const Experiment before = load(ps_, out_, *name, quiet);
  return std::make_pair(before.e_.p, before.e_.box);
}

std::optional<PackingReport> Experiment::measure_start_packing(const RunAnalysis& a) const {
  std::string name;
  const auto start = start_state(&name);
  if (!start) {
    log_.info("packing measures: no state at the start of fracture ({} not in {}); their keys are null",
              name.empty() ? "no stage before it" : name, out_);
    return std::nullopt;
  }
  std::vector<std::uint8_t> crack_by_id(e_.p.size(), 0);
  for (std::size_t i = 0; i < e_.p.size(); ++i) crack_by_id[static_cast<std::size_t>(e_.p.id[i])] = a.cracks.kept[i];
  PackingOptions o;
  o.crystal_psi6 = ps_.real("analysis.crystal_psi6");
  o.large_hole = ps_.real("analysis.large_hole");
  o.g6_range = ps_.real("analysis.g6_range");
  o.rattler_contacts = static_cast<int>(ps_.integer("analysis.rattler_contacts"));
  o.frictional = true;  // z_iso of the analysed stage's friction (analysis/rigidity.hpp)
  for (const auto& sc : ps_.stages)
    if (make_stage(sc.type)->analyze_at_end()) o.frictional = stage_contact(sc).mu > 0;
  return measure_packing(start->first, start->second, crack_by_id, o);
}

std::vector<std::string> motion_keys() {
  std::vector<std::string> k;
  for (const char* w : motion_windows)
    for (const char* s : motion_stats) k.push_back(fmt::format("d2min_{}_{}", w, s));
  for (const char* w : motion_windows)
    for (const char* s : displacement_stats) k.push_back(fmt::format("nonaffine_{}_{}", w, s));
  k.push_back("shear_modulus_relax");
  k.push_back("shear_modulus_fracture");
  return k;
}

std::vector<std::string> carried_motion_keys() {
  std::vector<std::string> k;
  for (const char* s : motion_stats) k.push_back(fmt::format("d2min_prepeak_{}", s));
  for (const char* s : displacement_stats) k.push_back(fmt::format("nonaffine_prepeak_{}", s));
  k.push_back("shear_modulus_fracture");
  return k;
}

NonaffineResult Experiment::motion_between(const PositionsById& from, const Particles& to, const Box& box) const {
  PositionsById now;
  now.take(to, box.lx());
  if (from.x.size() != now.x.size()) throw std::runtime_error("non-affine motion: the two states differ in powders");
  std::vector<double> radius(to.size());
  std::vector<std::uint8_t> free(to.size());
  for (std::size_t i = 0; i < to.size(); ++i) {
    const auto k = static_cast<std::size_t>(to.id[i]);
    radius[k] = to.radius[i];
    free[k] = to.group_of(i) == Group::Free ? 1 : 0;
  }
  NonaffineOptions o;
  o.cutoff = ps_.real("analysis.d2min_cutoff");
  o.threshold = ps_.real("analysis.d2min_threshold");
  o.range = ps_.real("analysis.d2min_range");
  return nonaffine_motion({from.x, from.y, now.x, now.y, radius, free, box.xlo, from.lx, now.lx}, o);
}

void Experiment::record_motion() {
  std::vector<std::pair<std::string, double>> v;  // NaN: null
  auto add = [&](const char* window, const std::optional<NonaffineResult>& r) {
    const std::vector<double> vals = r ? motion_values(*r) : std::vector<double>(5, NAN);
    for (std::size_t k = 0; k < vals.size(); ++k)
      v.emplace_back(fmt::format("d2min_{}_{}", window, motion_stats[k]), vals[k]);
    const std::vector<double> u = r ? displacement_values(*r) : std::vector<double>(3, NAN);
    for (std::size_t k = 0; k < u.size(); ++k)
      v.emplace_back(fmt::format("nonaffine_{}_{}", window, displacement_stats[k]), u[k]);
  };
  // The analysed stage and the one before it (the relaxation in the paper's protocol).
  std::size_t k = 0;
  while (k < ps_.stages.size() && !make_stage(ps_.stages[k].type)->analyze_at_end()) ++k;
  Log quiet;
  quiet.quiet = true;
  auto state_in = [&](const std::string& name) -> std::optional<Experiment> {
    if (!fs::exists(fs::path(out_) / name)) return std::nullopt;
    return load(ps_, out_, name, quiet);
  };
  // The relaxation as one window, from its start (in memory, or the end checkpoint of
  // the stage before it) to its end (the analysed stage's start).
  std::string name;
  const auto start = start_state(&name);
  std::optional<NonaffineResult> relax;
  if (start && k >= 1 && k < ps_.stages.size() && ps_.stages[k - 1].type == "relax") {
    PositionsById at_start = relax_start_;
    if (at_start.empty() && k >= 2)
      if (const auto a = state_in("checkpoint_end_" + ps_.stages[k - 2].type + ".bin"))
        at_start.take(a->e_.p, a->e_.box.lx());
    if (!at_start.empty()) relax = motion_between(at_start, start->first, start->second);
  }
  add("relax", relax);
  PositionsById from;
  if (start) from.take(start->first, start->second.lx());
  // Before the shear-force peak (the solid's response): the stage's positions at the peak.
  const PositionsById* peak = stage_ ? stage_->at_peak() : nullptr;
  std::optional<NonaffineResult> prepeak;
  if (start && peak && !peak->empty()) {
    Particles at = e_.p;  // the powders by slot, moved to where they were at the peak
    for (std::size_t i = 0; i < at.size(); ++i) {
      at.x[i] = peak->x[static_cast<std::size_t>(at.id[i])];
      at.y[i] = peak->y[static_cast<std::size_t>(at.id[i])];
    }
    Box b = e_.box;
    b.xhi = b.xlo + peak->lx;
    prepeak = motion_between(from, at, b);
  }
  add("prepeak", prepeak);
  std::optional<NonaffineResult> whole;
  if (start) whole = motion_between(from, e_.p, e_.box);
  add("fracture", whole);
  // The shear moduli: the initial slope of the shear force per width against strain,
  // without the stage's first row (the state before the gray layer's velocity steps up,
  // which adds a viscous jump at once).
  const std::string ts = (fs::path(out_) / "timeseries.csv").string();
  const auto rows = stage_shear_rows(ts, "relax");
  std::vector<double> strain, stress;
  for (std::size_t r = 1; r < rows.size(); ++r)
    strain.push_back(rows[r].first), stress.push_back(rows[r].second / e_.box.lx());
  v.emplace_back("shear_modulus_relax", initial_modulus(strain, stress, ps_.real("analysis.modulus_strain")).modulus);
  // The fracture's from every step of the running stage (the force on gray oscillates from
  // step to step, more than timeseries.csv's rows resolve).
  v.emplace_back("shear_modulus_fracture", stage_ ? stage_->shear_modulus() : double(NAN));
  const auto carried_keys = carried_motion_keys();
  const bool carry = !stage_;  // crumble analyze: the stage, its positions at the peak and its sums are gone
  for (const auto& [key, val] : v) {
    std::string text = json_num(val);
    if (carry && std::find(carried_keys.begin(), carried_keys.end(), key) != carried_keys.end())
      text = carried_or(key, "null");
    analysis_items_.emplace_back(key, text);
  }
  auto val = [&](const std::string& key) {
    for (const auto& [kk, vv] : v)
      if (kk == key) return vv;
    return double(NAN);
  };
  log_.info("non-affine motion (D2_min, Falk and Langer 1998, neighbours within {:g} diameters, rearranging above {:g} "
            "diameters^2): relaxation mean {:.3g}, {:.3f} rearranging, correlation length {:.3g}; before the peak "
            "{}; the fracture mean {:.3g}, {:.3f} rearranging, correlation length {:.3g} diameters; shear modulus "
            "{:.4g} N/m (relaxation), {:.4g} N/m (fracture) over strain {:g}",
            ps_.real("analysis.d2min_cutoff"), ps_.real("analysis.d2min_threshold"), val("d2min_relax_mean"),
            val("d2min_relax_rearranging"), val("d2min_relax_corr_length"),
            carry ? std::string("(kept from summary.json)")
                  : fmt::format("mean {:.3g}, {:.3f} rearranging, correlation length {:.3g}", val("d2min_prepeak_mean"),
                                val("d2min_prepeak_rearranging"), val("d2min_prepeak_corr_length")),
            val("d2min_fracture_mean"), val("d2min_fracture_rearranging"), val("d2min_fracture_corr_length"),
            val("shear_modulus_relax"), val("shear_modulus_fracture"), ps_.real("analysis.modulus_strain"));
  log_.info("non-affine displacements (the sample's affine part removed): relaxation rms {:.3g}, correlation "
            "length {:.3g}, first zero {:.3g}; the fracture rms {:.3g}, correlation length {:.3g}, first zero {:.3g} "
            "(diameters)",
            val("nonaffine_relax_rms"), val("nonaffine_relax_corr_length"), val("nonaffine_relax_zero"),
            val("nonaffine_fracture_rms"), val("nonaffine_fracture_corr_length"), val("nonaffine_fracture_zero"));
}

void Experiment::progress_row() {
  const double strain = context().strain();
  std::string map;
  if (ps_.flag("analysis.progress_maps")) {
    fs::create_directories(fs::path(out_) / "crack_maps");
    map = (fs::path(out_) / "crack_maps" / fmt::format("strain_{:.4f}.png", strain)).string();
  }
  const RunAnalysis a = analyze_now(map);
  const std::string path = (fs::path(out_) / "fracture_progress.csv").string();
  const bool fresh = !fs::exists(path);
  std::ofstream f(path, std::ios::app);
  if (fresh) f << progress_header << "\n";
  // The share of the kept crack powders in the lowest and highest tenth of the height
  // (summary.json's crack_bottom_fraction / crack_top_fraction); empty without cracks.
  const bool prof = !a.height_profile.empty();
  // The non-affine motion since the last row (analysis/nonaffine.hpp); empty in the first.
  std::string motion = ",,,,";
  if (PositionsById* ref = stage_ ? stage_->window_start() : nullptr) {
    if (!ref->empty()) {
      const auto vals = motion_values(motion_between(*ref, e_.p, e_.box));
      motion.clear();
      for (std::size_t k = 0; k < vals.size(); ++k) {
        if (k) motion += ',';
        if (std::isfinite(vals[k])) motion += fmt::format("{:.6g}", vals[k]);
      }
    }
    ref->take(e_.p, e_.box.lx());
  }
  f << fmt::format("{},{:.10g},{:.8g},{:.8g},{},{},{},{},{},{},{},{:.6g},{},{},{},{}\n", e_.step_count, e_.time, strain,
                   -e_.rigid.fx, a.broken_contacts, a.cracks.n_crack, a.cracks.n_kept, a.cracks.cluster_sizes.size(),
                   a.has_fractal ? fmt::format("{:.6g}", a.boxes.fractal_dimension) : "",
                   a.has_fractal ? fmt::format("{:.6g}", a.boxes.r2) : "", a.fragments.count(a.min_cluster),
                   a.largest_fragment_fraction(), st_.fractured_strain >= 0 ? 1 : 0,
                   prof ? fmt::format("{:.6g}", a.height_profile.front()) : "",
                   prof ? fmt::format("{:.6g}", a.height_profile.back()) : "", motion);
  f.flush();
  if (!f) throw std::runtime_error(fmt::format("cannot write '{}': {}", path, std::strerror(errno)));
  ++progress_rows_;
}

void Experiment::reanalyze() {
  analyze_and_record();
  write_summary(st_.wall_before);
}

std::string Experiment::carried_or(const std::string& key, std::string otherwise) const {
  for (const auto& [k, v] : carried_)
    if (k == key) return v;
  return otherwise;
}

void Experiment::write_summary(double wall_total) {
  JsonObject params;
  for (const auto& s : parameter_table()) {
    const auto it = ps_.values.find(s.key);
    if (it != ps_.values.end()) {
      std::string lit = to_toml_literal(it->second);
      params.raw(s.key, std::holds_alternative<std::string>(it->second) ? json_str(std::get<std::string>(it->second)) : lit);
    }
  }
  std::string stages = "[";
  for (std::size_t k = 0; k < st_.done.size(); ++k) {
    const auto& r = st_.done[k];
    stages += (k ? ", " : "") + JsonObject()
                                    .str("type", r.type)
                                    .integer("steps", r.steps)
                                    .num("sim_time", r.sim_time)
                                    .num("wall_seconds", r.wall_seconds)
                                    .raw("rebuilds", r.rebuilds >= 0 ? std::to_string(r.rebuilds) : "null")
                                    .str("end", r.end_reason)
                                    .text();
  }
  stages += "]";
  // crumble analyze: the run's own version, commit, host, wall time and threads stay (its
  // summary.json's, carried), and the analysing binary is named beside them.
  const bool reanalysed = !carried_or("crumble_commit", "").empty();
  JsonObject j;
  j.raw("crumble_version", carried_or("crumble_version", json_str(CRUMBLE_VERSION)))
      .raw("crumble_commit", carried_or("crumble_commit", json_str(build_commit())))
      .raw("host_cpu", carried_or("host_cpu", json_str(host_cpu().label())));
  if (reanalysed) j.str("analyzed_by_commit", build_commit());
  j.integer("particles", static_cast<std::int64_t>(e_.p.size()))
      .num("dt", e_.set.dt)
      .integer("steps", e_.step_count)
      .num("sim_time", e_.time)
      .raw("wall_seconds", carried_or("wall_seconds", json_num(wall_total)))
      .raw("threads", carried_or("threads", std::to_string(omp_get_max_threads())))
      .raw("stages", stages)
      .num("free_area_fraction", st_.free_area >= 0 ? st_.free_area : NAN)
      .num("mean_coordination", st_.coordination >= 0 ? st_.coordination : NAN)
      .num("six_contact_fraction", st_.six_fraction >= 0 ? st_.six_fraction : NAN)
      .num("peak_shear_strain", st_.peak_strain >= 0 ? st_.peak_strain : NAN)
      .num("fractured_at_strain", st_.fractured_strain >= 0 ? st_.fractured_strain : NAN)
      .num("saturated_at_strain", st_.saturated_strain >= 0 ? st_.saturated_strain : NAN)
      .raw("prefracture_formed_contacts", st_.prefracture_formed >= 0 ? std::to_string(st_.prefracture_formed) : "null")
      .raw("prefracture_lost_contacts", st_.prefracture_lost >= 0 ? std::to_string(st_.prefracture_lost) : "null")
      .num("prefracture_damaged_fraction", st_.prefracture_damaged >= 0 ? st_.prefracture_damaged : NAN)
      .raw("parameters", params.text());
  for (const auto& [k, v] : analysis_items_) j.raw(k, v);
  const std::string text = j.text(2) + "\n";
  write_file_atomic((fs::path(out_) / "summary.json").string(), std::vector<char>(text.begin(), text.end()));
}

int Experiment::run(std::int64_t max_steps, bool one_stage) {
  const auto t_start = std::chrono::steady_clock::now();
  auto wall_now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };
  const std::int64_t ts_every = ps_.integer("output.timeseries_every");
  const std::int64_t snap_every = ps_.integer("output.snapshot_every");
  // output.snapshot_interval in steps (dt is fixed for the run; at least every step).
  const double snap_dt = ps_.real("output.snapshot_interval");
  const std::int64_t snap_steps = snap_dt > 0 ? std::max<std::int64_t>(1, std::llround(snap_dt / e_.set.dt)) : 0;
  const std::int64_t ck_every = ps_.integer("output.checkpoint_every");
  const std::int64_t check_every = ps_.integer("output.check_every");
  const std::int64_t traj_every = ps_.integer("output.trajectory_every");
  const double max_ov = ps_.real("output.max_overlap");
  std::unique_ptr<TrajectoryCsv> traj;
  if (traj_every > 0) {
    const std::string path = (fs::path(out_) / "trajectory.csv").string();
    const bool fresh = !fs::exists(path);
    traj = std::make_unique<TrajectoryCsv>(path, !fresh);
    if (fresh) traj->write(e_.step_count, e_.time, e_.p);
  }
  if (!announced_) {
    log_.info("{}", dt_reason);
    log_.info("{} powders, {} thread(s), skin {:.3g} m, pair loop with {} lanes, sums {}; CPU {}", e_.p.size(),
              omp_get_max_threads(), e_.set.skin, lane_set_name(lane_set()), sum_variant_reason(), host_cpu().label());
    announced_ = true;
  }
  std::int64_t taken = 0;  // steps in this call
  e_.drop_ahead();  // the state may have been changed since the last call (Python)

  for (; st_.stage < static_cast<std::int32_t>(ps_.stages.size()); ++st_.stage) {
    const StageConfig& sc = ps_.stages[st_.stage];
    const bool starting = !st_.begun;
    if (starting) {
      begin_stage(sc);
      st_.begun = true;
      if (stage_->writes_timeseries()) timeseries_row(sc);
    }
    auto x = context();
    const std::int64_t analyze_every = stage_->analyze_every(x, sc);
    if (starting && analyze_every > 0) progress_row();
    Progress prog(fmt::format("{}/{} {}", st_.stage + 1, ps_.stages.size(), sc.type), st_.stage_total,
                  ps_.integer("output.progress_every"), stage_->ends_before_total(sc));
    auto t_stage = std::chrono::steady_clock::now();
    std::string reason;
    const bool look_ahead = ps_.flag("time.look_ahead") && !stage_->moves_powders();
    while (true) {
      // The step budget is checked before done(), which may keep state (the rest check).
      if (max_steps >= 0 && taken >= max_steps) {
        st_.stage_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stage).count();
        st_.wall_before += wall_now();
        return 0;
      }
      // SIGTERM / SIGINT: the step is done; keep it in a checkpoint and stop.
      if (const int sig = stop_requested()) {
        st_.stage_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stage).count();
        st_.wall_before += wall_now();
        write_checkpoint("checkpoint.bin");
        log_.info("{} received: checkpoint written at step {} (stage {}, {} steps into it)", signal_name(sig),
                  e_.step_count, sc.type, st_.stage_step);
        log_.info("interrupted at step {}; continue with crumble run --resume {}", e_.step_count, out_);
        return 128 + sig;
      }
      if (stage_->done(x, sc, reason)) break;
      prog.set_total(st_.stage_total);
      ++taken;
      stage_->before_step(x, sc);
      e_.step(look_ahead);
      ++st_.stage_step;
      stage_->after_step(x, sc);
      const auto n = e_.step_count;
      if (n % check_every == 0) {
        const auto fault = e_.check(max_ov);
        if (fault.bad) {
          log_.info("BLOW-UP at step {} (t = {:.6g} s, stage {}): {}. Likely cause: time step too large for the "
                    "impact speeds (lower time.dt or time.safety, or stage.compress.wall_vmax), or a pressure too "
                    "high for the powders. {}",
                    n, e_.time, sc.type, fault.what,
                    fs::exists(fs::path(out_) / "checkpoint.bin")
                        ? fmt::format("The last good checkpoint is kept: {}/checkpoint.bin", out_)
                        : std::string("No checkpoint was written before it (output.checkpoint_every)."));
          return 1;
        }
      }
      if (n % ts_every == 0) timeseries_row(sc);
      if (analyze_every > 0 && st_.stage_step % analyze_every == 0) progress_row();
      if (traj && n % traj_every == 0) traj->write(n, e_.time, e_.p);
      if ((snap_every > 0 && n % snap_every == 0) || (snap_steps > 0 && n % snap_steps == 0)) write_snapshot(sc.type);
      if (ck_every > 0 && n % ck_every == 0) {
        const auto now = std::chrono::steady_clock::now();
        st_.stage_wall += std::chrono::duration<double>(now - t_stage).count();
        t_stage = now;
        const double keep = st_.wall_before;
        st_.wall_before = keep + wall_now();
        write_checkpoint("checkpoint.bin");
        st_.wall_before = keep;
      }
      prog.update(st_.stage_step, stage_->progress(x));
    }
    e_.drop_ahead();  // the next stage's begin may move powders
    st_.stage_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stage).count();
    prog.finish(reason);
    end_stage(sc, reason);
    st_.begun = false;
    stage_.reset();
    // Stage-end checkpoint: the next stage starts from here.
    const double keep = st_.wall_before;
    st_.wall_before = keep + wall_now();
    ++st_.stage;
    write_checkpoint("checkpoint.bin");
    write_checkpoint(fmt::format("checkpoint_end_{}.bin", sc.type));
    --st_.stage;
    st_.wall_before = keep;
    if (one_stage) {
      ++st_.stage;
      if (finished()) break;
      st_.wall_before += wall_now();
      return 0;
    }
  }
  write_summary(st_.wall_before + wall_now());
  return 0;
}

}  // namespace crumble
