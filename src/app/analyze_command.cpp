#include <filesystem>
#include <fstream>
#include <sstream>
#include <optional>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "analysis/prefracture_damage.hpp"
#include "core/version.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/run_lock.hpp"
#include "neighbor/contact_list.hpp"
#include "protocol/experiment.hpp"

namespace crumble {

namespace fs = std::filesystem;

namespace {
// The checkpoint written when the stage before the first stage of type `type` ended:
// the state at the start of that stage.
std::string checkpoint_before(const ParamSet& ps, const std::string& type) {
  for (std::size_t k = 0; k < ps.stages.size(); ++k)
    if (ps.stages[k].type == type) {
      if (k == 0) break;
      return "checkpoint_end_" + ps.stages[k - 1].type + ".bin";
    }
  throw ConfigError(fmt::format("analysis.crack_reference = \"{}\": the run has no '{}' stage after another stage",
                                type, type));
}

// The contacts of `ref` (a state before the layers were picked) as a stage begun on it
// sees them: without the pairs inside a layer of `now` (neighbor/contact_list.hpp).
std::vector<IdPair> contacts_with_layers_of(Engine& ref, const Particles& now) {
  std::vector<std::uint8_t> group_of_id(now.size());
  for (std::size_t i = 0; i < now.size(); ++i) group_of_id[now.id[i]] = now.group[i];
  std::vector<IdPair> out;
  for (const auto& [a, b] : ref.touching_pairs())
    if (!skip_pair(group_of_id[a], group_of_id[b])) out.emplace_back(a, b);
  return out;
}
// The values (JSON text) of `keys` in the run's summary.json, those it has.
std::vector<std::pair<std::string, std::string>> summary_values(const std::string& dir,
                                                                const std::vector<std::string>& keys) {
  std::ifstream in(fs::path(dir) / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& k : keys) {
    const std::string tag = "\"" + k + "\": ";
    const auto at = text.find(tag);
    if (at == std::string::npos) continue;
    const auto from = at + tag.size();
    std::size_t to = std::string::npos;
    if (from < text.size() && text[from] == '"') {  // a string: to its closing quote, past escapes
      for (std::size_t c = from + 1; c < text.size(); ++c)
        if (text[c] == '\\') ++c;
        else if (text[c] == '"') { to = c + 1; break; }
    } else {
      to = text.find_first_of(",\n}", from);
    }
    out.emplace_back(k, text.substr(from, to == std::string::npos ? std::string::npos : to - from));
  }
  return out;
}
}  // namespace

int analyze_command(const std::string& dir, const std::vector<std::string>& sets) {
  ParamSet ps;
  std::string reference_checkpoint;  // non-empty: the initial network is read from it ...
  std::vector<IdPair> reference;     // ... and is this
  std::optional<RunDirLock> lock;    // it rewrites summary.json and the maps: one writer
  try {
    const auto cfg = fs::path(dir) / "config.toml";
    if (!fs::exists(cfg)) throw ConfigError(fmt::format("{}: no config.toml (not a run directory)", dir));
    lock.emplace(dir);
    if (!fs::exists(fs::path(dir) / "checkpoint_end_fracture.bin"))
      throw ConfigError(fmt::format("{}: no checkpoint_end_fracture.bin; the fracture stage has not finished", dir));
    ps = load_config(cfg.string());
    const std::string run_reference = ps.text("analysis.crack_reference");
    for (const auto& s : sets) {
      if (s.rfind("analysis.", 0) != 0)
        throw ConfigError(fmt::format("--set {}: analyze only changes analysis.* keys (see `crumble params`)", s));
      apply_override(ps, s);
    }
    if (ps.text("analysis.crack_reference") != run_reference) {
      reference_checkpoint = checkpoint_before(ps, ps.text("analysis.crack_reference"));
      if (!fs::exists(fs::path(dir) / reference_checkpoint))
        throw ConfigError(fmt::format("{}: no {}, the state that analysis.crack_reference = \"{}\" reads", dir,
                                      reference_checkpoint, ps.text("analysis.crack_reference")));
    }
    Log quiet;  // verify the checkpoints before anything in the directory changes
    quiet.quiet = true;
    auto checked = Experiment::load(ps, dir, "checkpoint_end_fracture.bin", quiet);
    if (!reference_checkpoint.empty())
      reference = contacts_with_layers_of(Experiment::load(ps, dir, reference_checkpoint, quiet).engine(),
                                          checked.engine().p);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const CheckpointError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  try {
    Log log((fs::path(dir) / "log.txt").string());
    log.info("crumble {} analyze {}{}", version_text(), dir, sets.empty() ? "" : fmt::format(" --set {}", fmt::join(sets, " --set ")));
    auto x = Experiment::load(ps, dir, "checkpoint_end_fracture.bin", log);
    if (!reference_checkpoint.empty()) {
      x.set_initial_contacts(std::move(reference));
      log.info("initial contacts for the crack analysis: those of {} (analysis.crack_reference = \"{}\")",
               reference_checkpoint, ps.text("analysis.crack_reference"));
    }
    // Runs from before format 6 (or a --from run): the damage before the fracture from
    // the compression's and the relaxation's end checkpoints.
    // So is analysis.prefracture_reference = "compression" (the network of the compression's end).
    const bool from_end = ps.text("analysis.prefracture_reference") == "compression";
    if ((x.state().prefracture_lost < 0 || from_end) && fs::exists(fs::path(dir) / "checkpoint_end_compress.bin") &&
        fs::exists(fs::path(dir) / "checkpoint_end_relax.bin")) {
      Log quiet;
      quiet.quiet = true;
      auto formed = Experiment::load(ps, dir, "checkpoint_end_compress.bin", quiet).engine().touching_pairs();
      auto relax = Experiment::load(ps, dir, "checkpoint_end_relax.bin", quiet);
      const Engine& r = relax.engine();
      log.info("damage before the fracture: from checkpoint_end_compress.bin to checkpoint_end_relax.bin");
      x.record_prefracture_damage(prefracture_damage(r.p, formed, r.touching_pairs()), r.p, r.box);
    }
    // The non-affine motion before the shear-force peak needs the positions at the peak,
    // which only the running stage holds: kept from the run's summary.json.
    // So are the run's own version, commit, host, wall time and threads (the analysing
    // binary is named beside them: analyzed_by_commit).
    auto keys = carried_motion_keys();
    keys.insert(keys.end(), {"crumble_version", "crumble_commit", "host_cpu", "wall_seconds", "threads"});
    x.carry_items(summary_values(dir, keys));
    x.reanalyze();
    log.info("updated {}/summary.json and crack_map.png", dir);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace crumble
