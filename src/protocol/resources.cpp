#include "protocol/resources.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "integrate/time_step.hpp"
#include "io/system_memory.hpp"
#include "neighbor/contact_list.hpp"
#include "protocol/setup.hpp"

namespace crumble {

namespace {
template <class V>
constexpr double el(const V&) {
  return static_cast<double>(sizeof(typename V::value_type));
}

// Bytes per powder of the particle arrays (Particles, structure of arrays).
double particle_bytes() {
  const Particles p;
  double b = 0;
  for (const auto* v :
       {&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.torque, &p.radius, &p.inv_mass, &p.inv_inertia, &p.mass})
    b += el(*v);
  return b + el(p.group) + el(p.id);
}

// Bytes per pair of the pair list (ContactList), and of its CSR index per powder.
double pair_bytes() {
  const ContactList c;
  return el(c.i) + el(c.j) + el(c.imx) + el(c.imy) + el(c.kh) + el(c.pull) + el(c.ds) + el(c.dmax) + el(c.fx) +
         el(c.fy) + el(c.fs) + el(c.touching) + el(c.jpairs);
}
double pair_index_bytes() {
  const ContactList c;
  return el(c.istart) + el(c.jstart);
}

bool has_stage(const ParamSet& ps, const char* type) {
  return std::any_of(ps.stages.begin(), ps.stages.end(), [&](const StageConfig& s) { return s.type == type; });
}
}  // namespace

std::uint64_t planned_powders(const ParamSet& ps) {
  if (ps.integer("sample.nx") > 0)
    return static_cast<std::uint64_t>(ps.integer("sample.nx")) * static_cast<std::uint64_t>(ps.integer("sample.ny"));
  const std::string path = particle_file_path(ps);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("particles.file: cannot open '{}'", path));
  // Lines with something on them, less the header.
  std::uint64_t lines = 0;
  bool content = false;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    if (*it == '\n') {
      lines += content ? 1 : 0;
      content = false;
    } else if (*it != '\r' && *it != ' ' && *it != '\t') {
      content = true;
    }
  }
  lines += content ? 1 : 0;
  return lines > 0 ? lines - 1 : 0;
}

RunEstimate estimate_run(const ParamSet& ps, int threads) {
  RunEstimate r;
  r.threads = std::max(1, threads);
  r.powders = planned_powders(ps);
  const double n = static_cast<double>(r.powders), k = contact_pairs_per_powder;
  const double t = static_cast<double>(r.threads);
  // The engine between steps: particles; positions at the last rebuild (x0, y0); the
  // packed line; the look-ahead's skip flag; the cell list (items, cell of each powder,
  // at most a cell start per powder); the pair index, and the history kept across a
  // rebuild (index, slot of then, and per pair j, ds, dmax); the transposition's
  // scratch, one count per thread and powder.
  const double per_powder = particle_bytes() + 2 * sizeof(double) + sizeof(PackedParticle) + 1 +
                            3 * sizeof(std::uint32_t) + pair_index_bytes() + 2 * sizeof(std::uint32_t) +
                            t * sizeof(std::uint32_t);
  const double per_pair = pair_bytes() + sizeof(std::uint32_t) + 2 * sizeof(double);
  // The contacts at the start of the relaxation or fracture, (id, id) each, kept to
  // find the crack powders (and written into each checkpoint).
  const bool layers = has_stage(ps, "relax") || has_stage(ps, "fracture");
  const double initial = layers ? k * 2 * sizeof(std::int64_t) : 0.0;
  // A checkpoint: the engine's arrays and the state, in the writer's buffer and its
  // sealed copy at once.
  const double checkpoint =
      2.0 * (particle_bytes() + 2 * sizeof(double) + pair_index_bytes() + k * pair_bytes() + initial);
  // A VTU snapshot: the point arrays it assembles (positions, velocities as 3-vectors,
  // cells, id, radius, omega, group, contacts, broken) and their byte copies.
  const double vtu = 2.0 * (6 * sizeof(double) + 3 * sizeof(std::int32_t)) + 1 + 3 * sizeof(double) +
                     sizeof(std::int64_t) + 3 * sizeof(std::int32_t);
  double bytes = process_bytes + n * (per_powder + k * per_pair + initial + std::max(checkpoint, vtu));
  if (has_stage(ps, "fracture") && ps.integer("sample.nx") > 0) {
    // The crack map: a 4-byte pixel, width x (about) width ny / nx.
    const double w = static_cast<double>(ps.integer("analysis.map_width"));
    bytes += 4.0 * w *
             std::min(20000.0,
                      w * static_cast<double>(ps.integer("sample.ny")) / static_cast<double>(ps.integer("sample.nx")));
  }
  r.bytes = bytes;
  r.step_seconds = powder_step_thread_seconds * n / t;
  if (ps.integer("sample.nx") > 0) {
    // The smallest and the largest powder the grid can hold, at rest in a closed box.
    const SampleSpec s = sample_spec(ps);
    const double amin = s.a0 * (1.0 - 0.01 * s.delta * s.truncation),
                 amax = s.a0 * (1.0 + 0.01 * s.delta * s.truncation);
    Particles two;
    two.add(0, 0, amin, 0, 0, 0, Group::Free, s.rho, 0);
    two.add(0, 0, amax, 0, 0, 0, Group::Free, s.rho, 1);
    r.dt = ps.is_auto("time.dt") ? auto_time_step(two, contact_params(ps), s.rho, time_step_rule(two, true, ps)).dt
                                 : ps.real("time.dt");
    for (const auto& st : ps.stages)
      if (st.type == "compress" && st.is_auto("max_time")) {
        // max_time = 2 H0 / top speed (compress_stage.cpp), H0 at most ny grid pitches.
        const double h0 = static_cast<double>(s.ny) * s.spacing * 2.0 * amax;
        const double v = st.text("mode") == "piston" ? st.real("wall_vmax") : st.real("affine_speed");
        r.compress_steps = static_cast<std::int64_t>(2.0 * h0 / v / r.dt);
      } else if (st.type == "compress") {
        r.compress_steps = static_cast<std::int64_t>(st.real("max_time") / r.dt);
      }
  }
  return r;
}

void check_memory(const ParamSet& ps, int threads) {
  const RunEstimate r = estimate_run(ps, threads);
  const auto avail = available_memory();
  if (!avail || r.bytes <= avail->bytes) return;
  const std::string sample = ps.integer("sample.nx") > 0
                                 ? fmt::format("{}sample.nx = {}, sample.ny = {}", ps.where("sample.nx"),
                                               ps.integer("sample.nx"), ps.integer("sample.ny"))
                                 : fmt::format("particles.file '{}'", particle_file_path(ps));
  throw ConfigError(
      fmt::format("{}: {} powders need about {} of memory, but {} is available ({}): run a smaller "
                  "sample, or on a machine with more memory",
                  sample, r.powders, format_bytes(r.bytes), format_bytes(avail->bytes), avail->source));
}

std::string describe_estimate(const RunEstimate& r) {
  const auto avail = available_memory();
  std::string s = fmt::format("estimate: {} powders need about {} of memory ({} available)", r.powders,
                              format_bytes(r.bytes), avail ? format_bytes(avail->bytes) : std::string("unknown"));
  // Large runs: also the time (a step of 100,000 powders takes about 2 ms at 2 threads).
  if (r.powders >= 100000) {
    auto hours = [](double sec) {
      return sec >= 3600 ? fmt::format("{:.1f} h", sec / 3600) : fmt::format("{:.0f} s", sec);
    };
    s += fmt::format(
        "; a step takes about {} at {} thread(s) ({:g} ns per powder-step and thread, measured on the "
        "paper's 200 x 200 runs), 1000 steps about {}",
        r.step_seconds >= 1 ? fmt::format("{:.2f} s", r.step_seconds) : fmt::format("{:.2f} ms", 1e3 * r.step_seconds),
        r.threads, 1e9 * powder_step_thread_seconds, hours(1000 * r.step_seconds));
    if (r.compress_steps > 0)
      s += fmt::format(
          "; the compression's time limit is {} steps of {:.4g} s (about {}; the 200 x 200 runs came "
          "to rest within 25-30% of theirs)",
          r.compress_steps, r.dt, hours(static_cast<double>(r.compress_steps) * r.step_seconds));
  }
  return s;
}

}  // namespace crumble
