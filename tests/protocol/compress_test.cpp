// The compression stage (Fig. 2 (1)): the motion rest criterion sees rest through the
// chatter of the velocity branch rule; the affine mode remaps every powder uniformly and
// drives the wall force to P_e; the isotropic mode also shrinks the width, drives both
// pressures to P_e and closes a hexagonal grid into a crystal; the stage continues exactly
// from a mid-stage checkpoint.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "io/config.hpp"
#include "io/log.hpp"
#include "protocol/experiment.hpp"
#include "protocol/validate.hpp"
#include "support/shell.hpp"

namespace fs = std::filesystem;
using namespace crumble;
using crumble::test::slurp;

namespace {
// 16 x 16 square grid, chi = 2 with adhesion during compression, the velocity branch
// rule: captured contacts chatter.
const char* compress_case = R"(
[sample]
nx = 16
ny = 16
delta = 1.0
seed = 5
lattice = "square"
[contact]
chi = 2.0
branch = "velocity"
[[stage]]
type = "compress"
adhesion = true
check_every = 500
[output]
timeseries_every = 500
checkpoint_every = 0
)";

fs::path scratch(const std::string& name) { return crumble::test::scratch_dir("crumble_compress", name); }

struct InProcess {
  ParamSet ps;
  fs::path dir;
  std::unique_ptr<Log> log;
  std::unique_ptr<Experiment> x;
  InProcess(const std::string& name, const std::vector<std::string>& sets, const char* toml = compress_case)
      : ps(parse_config(toml, "case.toml", ".")), dir(scratch(name)) {
    for (const auto& s : sets) apply_override(ps, s);
    log = std::make_unique<Log>((dir / "log.txt").string(), true);
    x = std::make_unique<Experiment>(ps, dir.string(), *log);
  }
};

double wall_force_over_pe(const Experiment& x) {
  const auto& w = const_cast<Experiment&>(x).engine().walls.back();
  return w.contact_force / (25.0 * const_cast<Experiment&>(x).engine().box.lx());
}
}  // namespace

TEST(Compress, MotionCriterionSeesRestThroughChatter) {
  InProcess r("motion", {});
  ASSERT_EQ(r.x->run(), 0);
  const auto log = slurp(r.dir / "log.txt");
  ASSERT_NE(log.find("stage compress ended: at rest"), std::string::npos) << log;
  EXPECT_EQ(log.find("WARNING"), std::string::npos) << log;
  EXPECT_NEAR(wall_force_over_pe(*r.x), 1.0, 0.1);
  const auto& e = r.x->engine();
  const double steps = static_cast<double>(e.step_count);
  // The kinetic energy stays at the chatter floor: the energy criterion on the same case
  // does not see rest within twice the time the motion criterion needed.
  InProcess q("energy", {"stage.compress.rest_criterion=\"energy\"",
                         "stage.compress.max_time=" + std::to_string(2.0 * steps * e.set.dt)});
  ASSERT_EQ(q.x->run(), 0);
  const auto qlog = slurp(q.dir / "log.txt");
  EXPECT_NE(qlog.find("stage compress ended: time limit"), std::string::npos) << qlog;
  EXPECT_GT(q.x->engine().kinetic_energy() / static_cast<double>(e.p.size()), 1e-12);
}

TEST(Compress, AffineRemapIsUniformBeforeContact) {
  // Before any contact the powders do not move by themselves (no gravity, v = 0): the
  // remap alone moves them, so y / H stays what it was for every powder.
  InProcess r("affine_uniform", {"stage.compress.mode=\"affine\""});
  auto& e = r.x->engine();
  std::vector<double> y0(e.p.size());
  const double H0 = e.walls.back().y - e.walls.front().y;
  for (std::size_t i = 0; i < e.p.size(); ++i) y0[e.p.id[i]] = e.p.y[i] / H0;
  ASSERT_EQ(r.x->run(1000), 0);
  ASSERT_EQ(e.touching, 0u);
  const double H = e.walls.back().y - e.walls.front().y;
  EXPECT_LT(H, 0.999 * H0);  // it did compress: rate_max 100/s over 1000 steps
  // The rate is rate_max while nothing touches: H = H0 (1 - rate dt)^n.
  EXPECT_NEAR(H / H0, std::pow(1.0 - 100.0 * e.set.dt, 1000), 1e-12);
  for (std::size_t i = 0; i < e.p.size(); ++i) EXPECT_NEAR(e.p.y[i] / H, y0[e.p.id[i]], 1e-12);
}

TEST(Compress, AffineReachesPePressureAndRest) {
  InProcess r("affine_rest", {"stage.compress.mode=\"affine\""});
  ASSERT_EQ(r.x->run(), 0);
  const auto log = slurp(r.dir / "log.txt");
  ASSERT_NE(log.find("stage compress ended: at rest"), std::string::npos) << log;
  // The criterion holds the window-mean wall force within 5% of P_e; the last step's
  // force fluctuates about it.
  EXPECT_NEAR(wall_force_over_pe(*r.x), 1.0, 0.2);
  // A dense packing: area fraction of the discs between the walls.
  const auto& e = r.x->engine();
  double area = 0;
  for (double a : e.p.radius) area += M_PI * a * a;
  const double phi = area / (e.box.lx() * (e.walls.back().y - e.walls.front().y));
  EXPECT_GT(phi, 0.70);  // adhesive discs (chi = 2) pack loosely
  EXPECT_LT(phi, 0.92);
}

TEST(Compress, IsotropicRemapIsUniformInBothDirectionsBeforeContact) {
  InProcess r("iso_uniform", {"stage.compress.mode=\"isotropic\""});
  auto& e = r.x->engine();
  const double H0 = e.walls.back().y - e.walls.front().y, L0 = e.box.lx(), x0 = e.box.xlo;
  std::vector<double> u0(e.p.size()), v0(e.p.size());
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    u0[e.p.id[i]] = (e.p.x[i] - x0) / L0;
    v0[e.p.id[i]] = e.p.y[i] / H0;
  }
  ASSERT_EQ(r.x->run(1000), 0);
  ASSERT_EQ(e.touching, 0u);
  const double shrink = std::pow(1.0 - 100.0 * e.set.dt, 1000);  // rate_max in both directions
  const double H = e.walls.back().y - e.walls.front().y, L = e.box.lx();
  EXPECT_NEAR(H / H0, shrink, 1e-12);
  EXPECT_NEAR(L / L0, shrink, 1e-12);
  EXPECT_EQ(e.box.xlo, x0);
  for (std::size_t i = 0; i < e.p.size(); ++i) {
    // Positions wrap at list rebuilds: compare modulo the width.
    const double u = (e.p.x[i] - x0) / L - u0[e.p.id[i]];
    EXPECT_NEAR(u - std::nearbyint(u), 0.0, 1e-12);
    EXPECT_NEAR(e.p.y[i] / H, v0[e.p.id[i]], 1e-12);
  }
}

TEST(Compress, IsotropicBringsBothPressuresToPe) {
  // Under the velocity rule P_xx alternates from step to step here (about 0.5 and 1.44
  // of P_e at seed 1): its window mean is taken over every step. Sampled only at the
  // checks (every 500 steps, always the same phase), seeds 1 and 2 never came to rest
  // within the time limit (0.0725 s) and seed 5 took 0.041 s; now each takes 5-6 ms,
  // as the affine mode does.
  for (const char* seed : {"5", "1", "2"}) {
    SCOPED_TRACE(seed);
    InProcess r(std::string("iso_rest_") + seed, {"stage.compress.mode=\"isotropic\"", std::string("sample.seed=") + seed});
    auto& e = r.x->engine();
    const double L0 = e.box.lx();
    ASSERT_EQ(r.x->run(), 0);
    const auto log = slurp(r.dir / "log.txt");
    ASSERT_NE(log.find("stage compress ended: at rest"), std::string::npos) << log;
    EXPECT_LT(e.box.lx(), 0.97 * L0);  // the width shrank
    // The captured contacts chatter (velocity rule, chi = 2): single steps swing by tens of
    // per cent, so the window means the criterion used are the measure.
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(mean wall force ([0-9.]+) of P_e, mean P_xx ([0-9.]+) of P_e after [0-9]+ steps \(([0-9.e-]+) s simulated)")))
        << log;
    EXPECT_NEAR(std::stod(m[1]), 1.0, 0.05);
    EXPECT_NEAR(std::stod(m[2]), 1.0, 0.05);
    EXPECT_LT(std::stod(m[3]), 0.015) << "rest came late: the P_xx window mean is aliased again?";
  }
}

TEST(Compress, IsotropicClosesAHexagonalGridIntoACrystal) {
  // Equal discs on a hexagonal grid at 1.1 diameters: compressed in both directions the
  // gaps close to touching, so the width falls to about 1/1.1 of the grid's and nearly
  // every powder has six contacts. (The affine mode keeps the horizontal gaps open.)
  const std::vector<std::string> hex = {"sample.lattice=\"hex\"", "sample.delta=0.0", "contact.chi=0.0",
                                        "stage.compress.adhesion=false"};
  auto with = [&](const char* mode) {
    auto s = hex;
    s.push_back(std::string("stage.compress.mode=\"") + mode + "\"");
    return s;
  };
  auto six = [](Experiment& x) {
    const auto c = x.engine().contact_counts();
    return static_cast<double>(std::count(c.begin(), c.end(), 6u)) / static_cast<double>(c.size());
  };
  InProcess iso("iso_hex", with("isotropic"));
  const double L0 = iso.x->engine().box.lx();
  ASSERT_EQ(iso.x->run(), 0);
  EXPECT_NEAR(iso.x->engine().box.lx() / L0, 1.0 / 1.1, 0.01);
  InProcess aff("affine_hex", with("affine"));
  ASSERT_EQ(aff.x->run(), 0);
  EXPECT_EQ(aff.x->engine().box.lx(), L0);
  EXPECT_GT(six(*iso.x), 0.75);  // 0.875 measured, the affine compression 0
  // Two measures of the vertical load agree: the contact virial's P_yy and the wall's
  // force per width (within the packing's residual vibration, a few per cent here).
  const auto& e = iso.x->engine();
  const auto w = e.contact_virial();
  const double H = e.walls.back().y - e.walls.front().y, L = e.box.lx();
  const double wall = e.walls.back().contact_force / L;
  EXPECT_NEAR(w[1] / (L * H), wall, 0.15 * wall);
  EXPECT_NEAR(w[0] / (L * H), 25.0, 0.15 * 25.0);  // and P_xx is P_e
  EXPECT_LT(six(*aff.x), 0.2);
}

TEST(Compress, ContinuesExactlyFromAMidStageCheckpoint) {
  for (const char* mode : {"piston", "affine", "isotropic"}) {
    // The piston runs to rest (the rest windows cross the checkpoint); the remaps stop at
    // 0.5 ms (about 9,000 steps), which the resumed run must keep too.
    std::vector<std::string> sets = {std::string("stage.compress.mode=\"") + mode + "\""};
    if (mode[0] != 'p') sets.push_back("stage.compress.max_time=5e-4");
    InProcess full(std::string("full_") + mode, sets);
    ASSERT_EQ(full.x->run(), 0);
    // Same run with a checkpoint every 1500 steps, abandoned after 4000 steps; resumed
    // from the checkpoint of step 3000 it must end in the same state, bit for bit.
    sets.push_back("output.checkpoint_every=1500");
    fs::path dir;
    {
      InProcess cut(std::string("cut_") + mode, sets);
      ASSERT_EQ(cut.x->run(4000), 0);
      ASSERT_FALSE(cut.x->finished());
      dir = cut.dir;
    }
    ParamSet ps = parse_config(compress_case, "case.toml", ".");
    for (const auto& o : sets) apply_override(ps, o);
    Log log((dir / "log2.txt").string(), true);
    Experiment x = Experiment::resume(ps, dir.string(), log);
    ASSERT_EQ(x.engine().step_count, 3000);
    ASSERT_EQ(x.run(), 0);
    const auto& a = full.x->engine().p;
    const auto& b = x.engine().p;
    ASSERT_GT(full.x->engine().step_count, 8000) << mode;
    ASSERT_EQ(full.x->engine().step_count, x.engine().step_count) << mode;
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.x, b.x) << mode;
    EXPECT_EQ(a.y, b.y) << mode;
    EXPECT_EQ(a.vy, b.vy) << mode;
    EXPECT_EQ(full.x->engine().box.xhi, x.engine().box.xhi) << mode;
  }
}

TEST(Compress, SettleShrinksTheCrystalToOverlapD0UnderPe) {
  // Equal discs (chi = 5) compressed into a crystal without adhesion, then settled with
  // it: a contact of the paper's law at rest on its departure branch has
  // f_out = f_el(d) - f_el(d0) = F, and F << f_el(d0) at P_e, so d = d0 = chi/100 (a_i + a_j)
  // whatever the load (the unloading rule; the velocity rule's chatter rests lower): the
  // isotropic settle shrinks the width (by at most 1 - chi/100, a
  // perfect crystal's), the piston settle, whose width is fixed, cannot.
  const std::vector<std::string> hex = {"sample.lattice=\"hex\"", "sample.delta=0.0", "contact.chi=5.0",
                                        "contact.branch=\"unloading\"", "stage.compress.adhesion=false",
                                        "stage.compress.mode=\"isotropic\""};
  auto with = [&](const char* settle) {
    auto s = hex;
    s.push_back(std::string("stage.compress.settle=\"") + settle + "\"");
    return s;
  };
  InProcess iso("settle_iso", with("isotropic"));
  ASSERT_EQ(iso.x->run(), 0);
  const auto log = slurp(iso.dir / "log.txt");
  std::smatch m;  // the adhesion-free rest's width, where the settle began
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(without adhesion, [0-9]+ contacts, width ([0-9.e-]+) m)"))) << log;
  EXPECT_NE(log.find("stage compress ended: at rest"), std::string::npos) << log;
  const auto& e = iso.x->engine();
  EXPECT_EQ(e.cp.chi, 5.0);
  const double shrink = e.box.lx() / std::stod(m[1].str());
  EXPECT_LT(shrink, 0.99);  // 0.981 measured (16 x 16, seed 5)
  EXPECT_GT(shrink, 0.95 - 0.002);
  // The formed network is the adhesion-free rest's.
  EXPECT_GT(iso.x->state().formed.size(), 600u);
  // Overlaps at d0 = 0.05 x 2 a0.
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& [a, b] : e.touching_pairs()) {
    std::size_t i = 0, j = 0;
    for (std::size_t k = 0; k < e.p.size(); ++k) {
      if (e.p.id[k] == a) i = k;
      if (e.p.id[k] == b) j = k;
    }
    double dx = e.p.x[j] - e.p.x[i];
    dx += e.box.image_shift_x(dx);
    sum += e.p.radius[i] + e.p.radius[j] - std::hypot(dx, e.p.y[j] - e.p.y[i]);
    ++n;
  }
  ASSERT_GT(n, 600u);
  EXPECT_NEAR(sum / static_cast<double>(n) / 1.0e-5, 1.0, 0.02);  // 1.0025 measured
  // settle = "mode" keeps the compression's mode: a piston's width stays the grid's.
  auto pv = with("mode");
  pv.push_back("stage.compress.mode=\"piston\"");
  InProcess pis("settle_piston", pv);
  const double L0 = pis.x->engine().box.lx();
  ASSERT_EQ(pis.x->run(), 0);
  EXPECT_EQ(pis.x->engine().box.lx(), L0);
  EXPECT_EQ(pis.x->engine().cp.chi, 5.0);
  EXPECT_NE(slurp(pis.dir / "log.txt").find("without adhesion"), std::string::npos);
}

TEST(Compress, ATimeLimitBeforeRestIsWarned) {
  // Cut in the adhesion-free phase (the settle then starts from a packing not at rest) and
  // in the settle: a warning each, naming the key; a compression at rest warns of nothing.
  InProcess r("time_limit", {"stage.compress.adhesion=false", "stage.compress.max_time=2e-4"});
  ASSERT_EQ(r.x->run(), 0);
  const auto log = slurp(r.dir / "log.txt");
  EXPECT_NE(log.find("WARNING: the compression without adhesion reached its time limit before rest (top at"),
            std::string::npos) << log;
  EXPECT_NE(log.find("the settle starts from a packing not at rest; stage.compress.max_time sets the limit"),
            std::string::npos) << log;
  EXPECT_NE(log.find("WARNING: the compression's settle reached its time limit before rest"), std::string::npos) << log;
  EXPECT_NE(log.find("the packing may not bear P_e"), std::string::npos) << log;
  InProcess q("time_limit_none", {"stage.compress.max_time=2e-4"});  // the case's adhesion: no settle
  ASSERT_EQ(q.x->run(), 0);
  const auto qlog = slurp(q.dir / "log.txt");
  EXPECT_NE(qlog.find("WARNING: the compression reached its time limit before rest"), std::string::npos) << qlog;
}

TEST(Compress, SettleIsSkippedWhereAdhesionAlreadyActsOrThereIsNone) {
  // The default settle has nothing to do with adhesion through the compression, or chi = 0.
  for (const char* extra : {"stage.compress.adhesion=true", "contact.chi=0.0"}) {
    const bool chi0 = extra[0] == 'c';
    InProcess r(std::string("settle_skip_") + (chi0 ? "chi0" : "adhesion"),
                {"stage.compress.settle=\"isotropic\"", extra, chi0 ? "stage.compress.adhesion=false" : extra});
    EXPECT_NO_THROW(validate_case(r.ps));
    ASSERT_EQ(r.x->run(1), 0);
    const auto log = slurp(r.dir / "log.txt");
    const std::string why = chi0 ? "contact.chi = 0" : "stage.compress.adhesion = true";
    EXPECT_NE(log.find("; no settle (" + why + ")"), std::string::npos) << log;
  }
  // With adhesion off and chi > 0 it is announced.
  InProcess on("settle_on", {"stage.compress.adhesion=false"});
  ASSERT_EQ(on.x->run(1), 0);
  EXPECT_NE(slurp(on.dir / "log.txt").find("then adhesion on (chi = 2%, ramped over chi/100 H"), std::string::npos);
}

TEST(Compress, SettleRampAutoScalesWithTheHeight) {
  // settle_ramp = "auto": chi/100 H / (settle_gain affine_speed) with the height H at the
  // settle's start, and chi rises linearly over it (chi 2, gain 0.5, affine_speed 0.1 m/s).
  const std::vector<std::string> s = {"stage.compress.adhesion=false", "stage.compress.settle=\"isotropic\"",
                                      "stage.compress.settle_ramp=\"auto\"", "stage.compress.settle_gain=0.5"};
  InProcess r("settle_auto", s);
  while (r.x->state().formed.empty()) ASSERT_EQ(r.x->run(500), 0);
  const auto log = slurp(r.dir / "log.txt");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(height ([0-9.e-]+) m; adhesion on \(chi = 2% over ([0-9.e-]+) s\))")))
      << log;
  const double H = std::stod(m[1].str()), ramp = std::stod(m[2].str());
  EXPECT_NEAR(ramp, 0.02 * H / (0.5 * 0.1), 1e-3 * ramp);
  const auto& e = r.x->engine();
  const double dt = e.set.dt;
  const auto steps = static_cast<std::int64_t>(0.5 * ramp / dt);  // halfway up the ramp
  ASSERT_EQ(r.x->run(steps), 0);
  // The settle began within the last run(500) (a check step): chi is between these.
  EXPECT_GE(r.x->engine().cp.chi, 2.0 * static_cast<double>(steps - 1) * dt / ramp);
  EXPECT_LE(r.x->engine().cp.chi, 2.0 * static_cast<double>(steps + 1000) * dt / ramp);
  EXPECT_LT(r.x->engine().cp.chi, 1.2);
}

TEST(Compress, SettleContinuesExactlyFromACheckpointInsideIt) {
  // The settle with a ramp: cut after the adhesion came on, resumed, the same end bit for bit.
  // Each phase is cut by a time limit of 3 ms (about 55,000 steps; the settle's rest at gain
  // 0.05 would take 16 times longer), which a resume must also keep.
  const std::vector<std::string> s = {"stage.compress.adhesion=false", "stage.compress.settle=\"isotropic\"",
                                      "stage.compress.settle_ramp=\"auto\"", "stage.compress.max_time=3e-3"};
  InProcess full("settle_full", s);
  ASSERT_EQ(full.x->run(), 0);
  fs::path dir;
  std::int64_t cut_at = 0;
  {
    InProcess probe("settle_probe", s);
    // Run to just after the settle began: the stage's first rest.
    while (probe.x->state().formed.empty()) ASSERT_EQ(probe.x->run(500), 0);
    cut_at = probe.x->engine().step_count;
  }
  ASSERT_LT(cut_at, full.x->engine().step_count);
  {
    auto t = s;
    t.push_back("output.checkpoint_every=500");
    InProcess cut("settle_cut", t);
    ASSERT_EQ(cut.x->run(cut_at + 1500), 0);
    ASSERT_FALSE(cut.x->finished());
    dir = cut.dir;
  }
  ParamSet ps = parse_config(compress_case, "case.toml", ".");
  for (const auto& o : s) apply_override(ps, o);
  apply_override(ps, "output.checkpoint_every=500");
  Log rlog((dir / "log2.txt").string(), true);
  Experiment x = Experiment::resume(ps, dir.string(), rlog);
  EXPECT_FALSE(x.state().formed.empty());
  ASSERT_EQ(x.run(), 0);
  ASSERT_EQ(full.x->engine().step_count, x.engine().step_count);
  EXPECT_EQ(full.x->engine().p.x, x.engine().p.x);
  EXPECT_EQ(full.x->engine().p.y, x.engine().p.y);
  EXPECT_EQ(full.x->engine().box.xhi, x.engine().box.xhi);
  EXPECT_EQ(full.x->state().formed, x.state().formed);
}
