#include <filesystem>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "protocol/experiment.hpp"

namespace crumble {

namespace fs = std::filesystem;

int analyze_command(const std::string& dir, const std::vector<std::string>& sets) {
  ParamSet ps;
  try {
    const auto cfg = fs::path(dir) / "config.toml";
    if (!fs::exists(cfg)) throw ConfigError(fmt::format("{}: no config.toml (not a run directory)", dir));
    if (!fs::exists(fs::path(dir) / "checkpoint_end_fracture.bin"))
      throw ConfigError(fmt::format("{}: no checkpoint_end_fracture.bin; the fracture stage has not finished", dir));
    ps = load_config(cfg.string());
    for (const auto& s : sets) {
      if (s.rfind("analysis.", 0) != 0)
        throw ConfigError(fmt::format("--set {}: analyze only changes analysis.* keys (see `crumble params`)", s));
      apply_override(ps, s);
    }
    Log quiet;  // verify the checkpoint before anything in the directory changes
    quiet.quiet = true;
    Experiment::load(ps, dir, "checkpoint_end_fracture.bin", quiet);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const CheckpointError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  try {
    Log log((fs::path(dir) / "log.txt").string());
    log.info("crumble {} analyze {}{}", CRUMBLE_VERSION, dir, sets.empty() ? "" : fmt::format(" --set {}", fmt::join(sets, " --set ")));
    auto x = Experiment::load(ps, dir, "checkpoint_end_fracture.bin", log);
    x.reanalyze();
    log.info("updated {}/summary.json and crack_map.png", dir);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace crumble
