#include "protocol/validate.hpp"

#include <omp.h>

#include <cmath>
#include <filesystem>
#include <numeric>

#include <fmt/format.h>

#include "io/particle_csv.hpp"
#include "protocol/input_check.hpp"
#include "protocol/resources.hpp"
#include "protocol/sample.hpp"
#include "protocol/setup.hpp"

namespace crumble {

namespace {
// skin as choose_time_step sets it: neighbor.skin mean diameters.
double skin_of(const ParamSet& ps, const Particles& p) {
  const double mean_a = std::accumulate(p.radius.begin(), p.radius.end(), 0.0) / static_cast<double>(p.size());
  return ps.real("neighbor.skin") * 2.0 * mean_a;
}

// The grid sample as the run would build it: no two powders may touch and every powder
// lies inside the box (section 3: "no two touching").
void check_grid(const ParamSet& ps) {
  const SampleSpec s = sample_spec(ps);
  if (!s.random && s.jitter > 0.999 * max_jitter(s))
    throw ConfigError(fmt::format(
        "{}sample.jitter = {:g} is more than the gap between the grid's powders allows: with sample.spacing = {:g} "
        "on the {} grid the offset must stay below {} (1 - 1/spacing) = {:.4g} of the pitch, or neighbours could "
        "overlap (the sample would silently use less); lower sample.jitter or raise sample.spacing",
        ps.where("sample.jitter"), s.jitter, s.spacing, s.hex ? "hexagonal" : "square",
        s.hex ? "1/(1 + sqrt 3)" : "0.5", 0.999 * max_jitter(s)));
  Sample smp;
  try {
    smp = make_sample(s);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}{}", ps.where("sample.lattice"), e.what()));
  }
  PlacementRules r;
  r.max_overlap = 0.0;
  r.closed_y = true;
  r.skin = skin_of(ps, smp.p);
  r.limit_name = "none (the grid sample starts with no two powders touching)";
  r.name = [&](std::size_t k) {
    return fmt::format("grid sample row {}, column {}", k / static_cast<std::size_t>(s.nx) + 1,
                       k % static_cast<std::size_t>(s.nx) + 1);
  };
  r.hint = fmt::format("the sample.* parameters (spacing = {:g}, jitter = {:g}, lattice = {}, delta = {:g}, "
                       "truncation = {:g}) give an impossible start: raise sample.spacing or lower sample.jitter",
                       s.spacing, s.jitter, ps.text("sample.lattice"), s.delta, s.truncation);
  check_placement(smp.p, smp.box, r);
}

void check_file(const ParamSet& ps) {
  const std::string path = particle_file_path(ps);
  std::vector<std::size_t> lines;
  const Particles p = read_particle_csv(path, ps.real("material.rho"), &lines);
  const auto bx = ps.range("box.x"), by = ps.range("box.y");
  if (!(bx[0] < bx[1]))
    throw ConfigError(fmt::format("{}box.x = [{}, {}]: needs [lo, hi] with lo < hi for a particle-file case",
                                  ps.where("box.x"), bx[0], bx[1]));
  if (!(by[0] < by[1]))
    throw ConfigError(fmt::format("{}box.y = [{}, {}]: needs [lo, hi] with lo < hi for a particle-file case",
                                  ps.where("box.y"), by[0], by[1]));
  const bool closed = ps.flag("box.y_walls");
  const Box box{bx[0], bx[1], by[0], by[1], !closed};
  const double limit = ps.real("output.max_overlap");
  PlacementRules r;
  r.max_overlap = limit;
  r.closed_y = closed;
  r.skin = skin_of(ps, p);
  r.limit_name = fmt::format("output.max_overlap = {:g}, the blow-up limit", limit);
  const std::string file = std::filesystem::path(path).filename().string();
  r.name = [&, path](std::size_t k) { return fmt::format("{}:{}", path, lines[k]); };
  r.hint = fmt::format("fix {} (box: {}box.x = [{:g}, {:g}], {}box.y = [{:g}, {:g}], "
                       "y_walls = {})",
                       file, ps.where("box.x"), bx[0], bx[1], ps.where("box.y"), by[0], by[1], closed);
  check_placement(p, box, r);
}
}  // namespace

void validate_case(const ParamSet& ps) {
  if (ps.stages.empty()) throw ConfigError("an empty stage list; nothing to run (without any stage key a case runs the paper's "
                        "compress, relax and fracture)");
  const auto nx = ps.integer("sample.nx"), ny = ps.integer("sample.ny");
  const bool grid = nx > 0;
  const bool file = !ps.text("particles.file").empty();
  if (grid && file) throw ConfigError("give either [sample] nx, ny or particles.file, not both");
  if (!grid && !file) throw ConfigError("no powders: set sample.nx and sample.ny (the paper's grid) or particles.file");
  if (grid) {
    if (nx < 3 || ny < 3)
      throw ConfigError(fmt::format("sample.nx = {}, sample.ny = {}: the grid needs at least 3 x 3 powders", nx, ny));
    if (ps.real("sample.delta") * ps.real("sample.truncation") >= 100.0)
      throw ConfigError(fmt::format("sample.delta = {} with sample.truncation = {} allows radii <= 0; need delta * "
                                    "truncation < 100",
                                    ps.real("sample.delta"), ps.real("sample.truncation")));
  }
  bool has_layers = false;
  for (const auto& st : ps.stages) {
    if (st.type == "compress" && !grid)
      throw ConfigError("stage 'compress' needs the paper's grid sample: set sample.nx and sample.ny (a case without "
                        "[[stage]] runs the paper's compress, relax and fracture; a particle file needs its own [[stage]] list)");
    if (st.type == "relax" || st.type == "fracture") has_layers = true;
    if (st.type == "fracture" && st.real("saturation_strain") < st.real("saturation_every"))
      throw ConfigError(fmt::format("stage.fracture.saturation_strain = {:g} is shorter than stage.fracture.saturation_every "
                                    "= {:g}: the crack powders must be counted at least twice over the window",
                                    st.real("saturation_strain"), st.real("saturation_every")));
  }
  if (has_layers) {
    if (!grid) throw ConfigError("stages 'relax' and 'fracture' need the grid sample (sample.nx, sample.ny)");
    const double layer = ps.real("boundary.layer");
    // After compression the rows stay about one mean diameter apart or less.
    if (static_cast<double>(ny) < 2.0 * layer + 3.0)
      throw ConfigError(fmt::format("sample.ny = {} is too small for two boundary layers of boundary.layer = {} mean "
                                    "diameters and a free core: need ny >= {}",
                                    ny, layer, static_cast<int>(std::ceil(2.0 * layer + 3.0))));
  }
  // A sample that cannot fit in memory, before anything is allocated for it.
  check_memory(ps, omp_get_max_threads());
  // The powders themselves: placements the run could not survive.
  if (grid) check_grid(ps);
  else check_file(ps);
}

}  // namespace crumble
