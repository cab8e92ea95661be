#include "protocol/sweep.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "analysis/breakpoint.hpp"
#include "analysis/kink_or_smooth.hpp"
#include "analysis/packing_measures.hpp"
#include "core/parameters.hpp"
#include "core/stop_request.hpp"
#include "protocol/experiment.hpp"

extern char** environ;

namespace crumble {

namespace fs = std::filesystem;

namespace {
std::vector<double> numbers(const toml::table& t, const std::string& key, const std::string& src) {
  std::vector<double> out;
  const auto* n = t.get(key);
  if (!n) return out;
  const auto* a = n->as_array();
  if (!a || a->empty())
    throw ConfigError(fmt::format("{}:{}: '{}' must be a non-empty array of numbers", src, n->source().begin.line, key));
  for (const auto& e : *a) {
    if (auto f = e.as_floating_point()) out.push_back(f->get());
    else if (auto i = e.as_integer()) out.push_back(static_cast<double>(i->get()));
    else throw ConfigError(fmt::format("{}:{}: '{}' must hold numbers only", src, e.source().begin.line, key));
  }
  return out;
}

std::string literal(const toml::node& n) {
  std::ostringstream ss;
  if (auto s = n.as_string()) return s->get();
  ss << toml::toml_formatter(n);
  // toml_formatter of a scalar gives its literal
  return ss.str();
}

// An integer key in [lo, hi]; a float, a string or a number out of range is the config's error (the cast of
// a float like 1e49 to int would be undefined).
int whole_number(const toml::table& t, const std::string& key, int fallback, long lo, long hi, const std::string& src) {
  const auto* n = t.get(key);
  if (!n) return fallback;
  const auto* i = n->as_integer();
  if (!i || i->get() < lo || i->get() > hi)
    throw ConfigError(fmt::format("{}:{}: {} = {} must be a whole number in [{}, {}]", src, n->source().begin.line, key,
                                  literal(*n), lo, hi));
  return static_cast<int>(i->get());
}

// The top-level numeric value of "key" in a summary.json written by crumble ("" if absent or null).
std::string json_value(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\": ";
  const auto p = text.find(k);
  if (p == std::string::npos) return "";
  const auto b = p + k.size();
  const auto e = text.find_first_of(",\n}", b);
  std::string v = text.substr(b, e - b);
  return v == "null" ? "" : v;
}
}  // namespace

SweepPlan load_sweep(const std::string& path, const std::string& out_override) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: {}", path, e.source().begin.line, e.source().begin.column, e.description()));
  }
  const std::set<std::string> known = {"base",     "out", "chi", "delta", "seeds", "threads_per_run", "parallel",
                                       "set",      "from", "from_checkpoint"};
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    if (!known.count(key)) {
      std::vector<std::string> all(known.begin(), known.end());
      throw ConfigError(fmt::format("{}:{}: unknown sweep key '{}'; nearest valid: {}", path, v.source().begin.line, key,
                                    fmt::join(nearest_keys(key, all), ", ")));
    }
  }
  SweepPlan plan;
  const fs::path dir = fs::absolute(path).parent_path();
  const auto base = t["base"].value<std::string>();
  const auto from = t["from"].value<std::string>();
  if (from) {
    // Each run continues a checkpoint of the same point of another sweep, with its config.
    if (base) throw ConfigError(fmt::format("{}: 'base' and 'from' exclude each other (a run continued from another "
                                            "sweep's checkpoint keeps that run's config; [set] changes its later stages)",
                                            path));
    const auto ck = t["from_checkpoint"].value<std::string>();
    if (!ck) throw ConfigError(fmt::format("{}: 'from' needs 'from_checkpoint', the checkpoint of each run to continue, "
                                           "e.g. \"checkpoint_end_compress.bin\" or \"checkpoint_end_relax.bin\"", path));
    plan.from = fs::absolute(dir / *from).string();
    plan.from_checkpoint = *ck;
    std::error_code ec;  // a name the system refuses (too long, ...) is the config's error, not a crash
    if (!fs::is_directory(plan.from, ec))
      throw ConfigError(fmt::format("{}: from = '{}' is not a directory (a sweep's output directory){}", path,
                                    plan.from, ec ? fmt::format(": {}", ec.message()) : std::string()));
  } else {
    if (t["from_checkpoint"]) throw ConfigError(fmt::format("{}: 'from_checkpoint' goes with 'from'", path));
    if (!base) throw ConfigError(fmt::format("{}: 'base' (the run config of every point) is required", path));
    plan.base = fs::absolute(dir / *base).string();
    std::error_code ec;
    if (!fs::exists(plan.base, ec))
      throw ConfigError(fmt::format("{}: base config '{}' does not exist{}", path, plan.base,
                                    ec ? fmt::format(": {}", ec.message()) : std::string()));
  }
  plan.out = !out_override.empty() ? out_override
             : t["out"].value<std::string>() ? (dir / *t["out"].value<std::string>()).string()
                                             : (fs::path("runs") / fs::path(path).stem()).string();
  auto chis = numbers(t, "chi", path), deltas = numbers(t, "delta", path), seeds = numbers(t, "seeds", path);
  if (chis.empty()) throw ConfigError(fmt::format("{}: 'chi' (array of adhesion strengths, %) is required", path));
  if (deltas.empty()) throw ConfigError(fmt::format("{}: 'delta' (array of size-distribution widths, %) is required", path));
  if (seeds.empty()) seeds = {1};
  for (double c : chis)
    if (c < 0 || c > 50) throw ConfigError(fmt::format("{}: chi = {} is out of range [0, 50] %", path, c));
  for (double s : seeds)
    if (!(s >= 0 && s <= 9e18) || s != std::floor(s))
      throw ConfigError(fmt::format("{}: seed {} must be a whole number in [0, 9e18]", path, s));
  for (double d : deltas)
    if (d < 0 || d > 30) throw ConfigError(fmt::format("{}: delta = {} is out of range [0, 30] %", path, d));
  plan.threads_per_run = whole_number(t, "threads_per_run", 1, 1, 1024, path);
  plan.parallel = whole_number(t, "parallel", 0, 0, 4096, path);  // 0: as many runs as the cores allow
  if (const auto* s = t["set"].as_table())
    for (auto&& [k, v] : *s) {
      const std::string key(k.str());
      if (!find_param(key)) {
        std::vector<std::string> all;
        for (const auto& p : parameter_table()) all.push_back(p.key);
        throw ConfigError(fmt::format("{}:{}: [set] unknown parameter '{}'; nearest valid: {}", path,
                                      v.source().begin.line, key, fmt::join(nearest_keys(key, all), ", ")));
      }
      plan.sets.push_back(v.is_string() ? fmt::format("{}=\"{}\"", key, literal(v))
                                        : fmt::format("{}={}", key, literal(v)));
    }
  for (double c : chis)
    for (double d : deltas)
      for (double s : seeds) {
        SweepPoint p{c, d, static_cast<long>(s), fmt::format("chi{:g}_delta{:g}_seed{}", c, d, static_cast<long>(s))};
        plan.points.push_back(p);
      }
  return plan;
}

std::vector<std::string> run_arguments(const SweepPlan& plan, const SweepPoint& pt, const std::string& exe) {
  const fs::path dir = fs::path(plan.out) / pt.name;
  if (fs::exists(dir / "summary.json")) return {};
  const std::string threads = std::to_string(plan.threads_per_run);
  if (fs::exists(dir / "checkpoint.bin")) return {exe, "run", "--resume", dir.string(), "--threads", threads};
  if (!plan.from.empty()) {  // chi, Delta and the seed are the source run's (the same name)
    std::vector<std::string> a = {exe,        "run",   "--from",  (fs::path(plan.from) / pt.name / plan.from_checkpoint).string(),
                                  "--out",    dir.string(), "--force", "--threads", threads};
    for (const auto& s : plan.sets) a.insert(a.end(), {"--set", s});
    return a;
  }
  std::vector<std::string> a = {exe, "run", plan.base, "--out", dir.string(), "--force", "--threads", threads};
  for (const auto& s : plan.sets) a.insert(a.end(), {"--set", s});
  a.insert(a.end(), {"--set", fmt::format("contact.chi={}", pt.chi), "--set", fmt::format("sample.delta={}", pt.delta),
                     "--set", fmt::format("sample.seed={}", pt.seed)});
  return a;
}

int run_point(const SweepPlan& plan, const SweepPoint& pt, const std::string& exe) {
  const auto args = run_arguments(plan, pt, exe);
  if (args.empty()) return 0;
  fs::create_directories(plan.out);
  const std::string console = (fs::path(plan.out) / (pt.name + ".console.txt")).string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, console.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // Each run in its own process group: a Ctrl-C at the terminal reaches the sweep only,
  // which passes a stop request on once (core/stop_request.hpp).
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  // It starts with SIGTERM and SIGINT blocked and unblocks them once its handlers are
  // in place, so a stop passed on at once is not lost (nor fatal) while it starts up.
  sigset_t mask;
  pthread_sigmask(SIG_SETMASK, nullptr, &mask);
  sigaddset(&mask, SIGTERM);
  sigaddset(&mask, SIGINT);
  posix_spawnattr_setsigmask(&at, &mask);
  posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setpgroup(&at, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, &at, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  if (rc != 0) return 127;
  register_child(pid);
  int st = 0;
  bool passed_on = false;
  for (pid_t w; (w = waitpid(pid, &st, WNOHANG)) == 0 || (w < 0 && errno == EINTR);) {
    if (const int sig = stop_requested(); sig && !passed_on) {
      ::kill(pid, sig);  // the run finishes its step, writes a checkpoint and exits 128 + sig
      passed_on = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  unregister_child(pid);
  return WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : 128;
}

std::vector<std::string> write_sweep_tables(const SweepPlan& plan, bool partial) {
  std::vector<std::string> keys = {"particles",          "fractal_dimension",     "fractal_fit_r2",
                                         "free_area_fraction", "mean_coordination",     "six_contact_fraction",
                                         "crack_powders",      "crack_clusters",        "broken_contacts",
                                         "fragments",          "fragments_min_cluster", "largest_fragment_fraction",
                                         "second_fragment_fraction", "peak_shear_strain", "fractured_at_strain",
                                         "saturated_at_strain", "crack_bottom_fraction", "crack_top_fraction",
                                         "prefracture_lost_contacts", "prefracture_damaged_fraction",
                                         "wall_seconds"};
  // The packing measures (analysis/packing_measures.cpp, one registry line each) and the
  // motion and rigidity keys (protocol/experiment.hpp motion_keys) before wall_seconds.
  const auto packing = packing_keys();
  keys.insert(keys.end() - 1, packing.begin(), packing.end());
  const auto motion = motion_keys();
  keys.insert(keys.end() - 1, motion.begin(), motion.end());
  std::ofstream csv(fs::path(plan.out) / "sweep.csv");
  csv << "chi,delta,seed,run_dir,status";
  for (const auto& k : keys) csv << "," << k;
  csv << "\n";
  // Per (chi, Delta): mean and sample standard deviation over the seeds.
  std::vector<std::string> stat_keys = {"fractal_dimension", "free_area_fraction", "six_contact_fraction",
                                              "mean_coordination", "crack_powders",       "crack_clusters",
                                              "fragments_min_cluster", "largest_fragment_fraction",
                                              "crack_bottom_fraction", "crack_top_fraction",
                                              "prefracture_damaged_fraction"};
  for (const auto& k : packing)
    if (k != "order_powders" && k != "isostatic_coordination") stat_keys.push_back(k);
  stat_keys.insert(stat_keys.end(), motion.begin(), motion.end());
  std::map<std::pair<double, double>, std::map<std::string, std::vector<double>>> vals;
  std::vector<std::string> failed;
  for (const auto& pt : plan.points) {
    const fs::path sum = fs::path(plan.out) / pt.name / "summary.json";
    std::string text;
    if (fs::exists(sum)) {
      std::ifstream in(sum);
      std::stringstream ss;
      ss << in.rdbuf();
      text = ss.str();
    }
    if (text.empty()) failed.push_back(pt.name);
    csv << fmt::format("{},{},{},{},{}", pt.chi, pt.delta, pt.seed, pt.name, text.empty() ? (partial ? "pending" : "failed") : "done");
    for (const auto& k : keys) csv << "," << (text.empty() ? "" : json_value(text, k));
    csv << "\n";
    if (text.empty()) continue;
    auto& v = vals[{pt.chi, pt.delta}];
    for (const auto& k : stat_keys) {
      const std::string x = json_value(text, k);
      if (!x.empty() && x != "NaN" && x != "nan") v[k].push_back(std::stod(x));
    }
  }
  std::ofstream sm(fs::path(plan.out) / "summary.csv");
  sm << "chi,delta";
  for (const auto& k : stat_keys) sm << "," << k << "_n," << k << "_mean," << k << "_sd";
  sm << "\n";
  for (const auto& [key, v] : vals) {
    sm << fmt::format("{},{}", key.first, key.second);
    for (const auto& k : stat_keys) {
      const auto it = v.find(k);
      const std::vector<double> empty;
      const auto& xs = it == v.end() ? empty : it->second;
      const MeanSd m = mean_sd(xs);
      sm << fmt::format(",{},{},{}", xs.size(), xs.empty() ? "" : fmt::format("{:.8g}", m.mean),
                        xs.size() < 2 ? "" : fmt::format("{:.8g}", m.sd));
    }
    sm << "\n";
  }

  // Delta_g per chi and measure: the two-segment fit of the seed means against Delta and
  // its spread by a bootstrap over seeds (each Delta's seeds resampled with replacement);
  // then sudden or gradual (analysis/kink_or_smooth.hpp) on every seed's value. S_f's
  // rows come first (the paper's Delta_g, Fig. 5).
  std::vector<std::string> shape_keys = {"free_area_fraction",    "fractal_dimension",        "six_contact_fraction",
                                         "mean_coordination",     "crack_powders",            "fragments_min_cluster",
                                         "largest_fragment_fraction", "psi6_global",          "psi6_local",
                                         "crystalline_fraction",  "local_free_area_sd",       "large_hole_fraction",
                                         "coordination_excess",   "rattler_fraction",         "d2min_relax_mean",
                                         "d2min_prepeak_mean",    "d2min_prepeak_rearranging", "d2min_prepeak_corr_length",
                                         "nonaffine_relax_zero",  "nonaffine_prepeak_zero",  "nonaffine_fracture_zero",
                                         "shear_modulus_relax"};
  std::ofstream bp(fs::path(plan.out) / "breakpoints.csv");
  bp << "chi,delta_g,slope_left,slope_right,rms,points,y_break,delta_g_boot_mean,delta_g_boot_sd,delta_g_p16,"
        "delta_g_p84,boot_samples,measure,delta_aicc,smooth_degree,kink_share,kink_breakpoint,kink_breakpoint_sd\n";
  for (const auto& measure : shape_keys) {
    std::map<double, std::map<double, std::vector<double>>> by;  // chi -> delta -> value per seed
    for (const auto& [key, v] : vals)
      if (const auto it = v.find(measure); it != v.end() && !it->second.empty()) by[key.first][key.second] = it->second;
    for (const auto& [chi, byd] : by) {
      std::vector<double> x, y, xa, ya;
      for (const auto& [d, v] : byd) {
        x.push_back(d);
        y.push_back(mean_sd(v).mean);
        for (const double a : v) xa.push_back(d), ya.push_back(a);
      }
      if (x.size() < 4) {
        bp << fmt::format("{},,,,,{},,,,,,,{},,,,,\n", chi, x.size(), measure);
        continue;
      }
      const auto f = fit_breakpoint(x, y);
      const auto boot = bootstrap_breakpoint(byd, 1000, 12345);
      const MeanSd b = mean_sd(boot);
      std::vector<double> sorted = boot;
      std::sort(sorted.begin(), sorted.end());
      auto pct = [&](double q) { return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))]; };
      bp << fmt::format("{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},", chi, f.breakpoint, f.slope_left,
                        f.slope_right, f.rms, x.size(), f.y_break, b.mean, b.sd, pct(0.16), pct(0.84), boot.size(),
                        measure);
      if (xa.size() >= 9) {
        const KinkOrSmooth k = kink_or_smooth(xa, ya);
        const KinkBootstrap kb = bootstrap_kink(byd, 200, 12345);
        bp << fmt::format("{:.6g},{},{:.6g},{:.6g},{:.6g}\n", k.delta_aicc, k.smooth_degree, kb.kink_share,
                          k.kink.breakpoint, kb.breakpoint_sd);
      } else {
        bp << ",,,,\n";
      }
    }
  }
  return failed;
}

MeanSd mean_sd(const std::vector<double>& v) {
  MeanSd r;
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= static_cast<double>(v.size());
  if (v.size() < 2) return r;
  double ss = 0;
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  r.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return r;
}

std::vector<double> bootstrap_breakpoint(const std::map<double, std::vector<double>>& by_delta, int samples,
                                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> out;
  std::vector<double> x, y;
  for (const auto& [d, v] : by_delta) x.push_back(d);
  for (int b = 0; b < samples; ++b) {
    y.clear();
    for (const auto& [d, v] : by_delta) {
      std::uniform_int_distribution<std::size_t> pick(0, v.size() - 1);
      double m = 0;
      for (std::size_t k = 0; k < v.size(); ++k) m += v[pick(rng)];
      y.push_back(m / static_cast<double>(v.size()));
    }
    out.push_back(fit_breakpoint(x, y).breakpoint);
  }
  return out;
}

}  // namespace crumble
