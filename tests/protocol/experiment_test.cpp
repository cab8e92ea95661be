// The staged experiment on small samples: compression to rest, the relaxation's
// triangle wave, the gray layer's force balance, the fracture end criterion, restart
// identity after SIGKILL, and the run's error paths.
#include <gtest/gtest.h>

#include <numeric>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "core/stop_request.hpp"
#include "io/config.hpp"
#include "support/shell.hpp"
#include "io/log.hpp"
#include "protocol/experiment.hpp"
#include "protocol/validate.hpp"

namespace fs = std::filesystem;
using namespace crumble;

namespace {
// A 16 x 16 sample with short stages. unloading branch rule: with the velocity rule a
// captured contact below d0 has no equilibrium and chatters at the time-step scale
// (README), so "at rest" is reached only with the unloading rule.
const char* small_case = R"(
[sample]
nx = 16
ny = 16
delta = 1.0
seed = 3
[contact]
chi = 2.0
branch = "unloading"
[[stage]]
type = "compress"
settle = "none"  # the settle has tests of its own (compress_test.cpp); here it would double the stage
check_every = 500
[[stage]]
type = "relax"
cycles = 1
[[stage]]
type = "fracture"
max_strain = 0.05
[output]
timeseries_every = 100
checkpoint_every = 5000
)";

fs::path scratch(const std::string& name) { return crumble::test::scratch_dir("crumble_exp", name); }

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& n) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == n) return i;
    throw std::runtime_error("no column " + n);
  }
};

Table read_csv(const fs::path& p) {
  std::ifstream in(p);
  Table t;
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  std::getline(in, line);
  t.header = split(line);
  while (std::getline(in, line)) t.rows.push_back(split(line));
  return t;
}

using crumble::test::slurp;

// The text of a run's end-of-fracture LAMMPS dump ("" if none).
std::string end_fracture_dump(const fs::path& run) {
  std::string text;
  for (const auto& e : fs::directory_iterator(run / "snapshots"))
    if (e.path().filename().string().rfind("end_fracture", 0) == 0 && e.path().extension() == ".dump")
      text = slurp(e.path());
  return text;
}

struct Run {
  ParamSet ps;
  fs::path dir;
};

Run run_in_process(const std::string& name, const std::string& toml, const std::vector<std::string>& sets = {}) {
  Run r{parse_config(toml, "case.toml", "."), scratch(name)};
  for (const auto& s : sets) apply_override(r.ps, s);
  Log log((r.dir / "log.txt").string(), true);
  Experiment x(r.ps, r.dir.string(), log);
  EXPECT_EQ(x.run(), 0);
  return r;
}

using crumble::test::Cmd;
Cmd sh(const std::string& args) { return crumble::test::crumble_cli(args); }
}  // namespace

TEST(Experiment, StagesOnASmallSample) {
  // Every default, the compression's settle among them.
  const auto r = run_in_process("stages", small_case, {"stage.compress.settle=\"isotropic\""});
  const auto log = slurp(r.dir / "log.txt");
  // 1. Compression reaches rest by its criteria (not by the time limit).
  EXPECT_NE(log.find("stage compress ended: at rest"), std::string::npos) << log;
  const auto t = read_csv(r.dir / "timeseries.csv");
  const auto cs = t.col("stage"), cstrain = t.col("strain"), cn = t.col("normal_force"), cwall = t.col("wall_y");
  // Packing fraction at the end of compression in the physical range of 2D disc packings.
  double wall_y = 0;
  for (const auto& row : t.rows)
    if (row[cs] == "compress") wall_y = std::stod(row[cwall]);
  const double a0 = 1e-4, pitch = 1.1 * 2 * a0 * 1.03;
  const double phi = 256 * M_PI * a0 * a0 / (16 * pitch * wall_y);  // radii ~ a0 (Delta = 1%)
  EXPECT_GT(phi, 0.70);
  EXPECT_LT(phi, 0.92);
  // 3. Relaxation: strain follows the triangle wave to +-gamma_0 = 2.35e-2.
  double smax = -1, smin = 1, last = 0;
  std::vector<double> normal;
  for (const auto& row : t.rows)
    if (row[cs] == "relax") {
      const double s = std::stod(row[cstrain]);
      smax = std::max(smax, s);
      smin = std::min(smin, s);
      last = s;
      normal.push_back(std::stod(row[cn]));
    }
  EXPECT_NEAR(smax, 2.35e-2, 0.02 * 2.35e-2);
  EXPECT_NEAR(smin, -2.35e-2, 0.02 * 2.35e-2);
  EXPECT_NEAR(last, 0.0, 2e-3);
  // The gray layer's mean vertical contact force balances P_0 * width (width = 16 pitches).
  double mean = 0;
  for (std::size_t k = normal.size() / 2; k < normal.size(); ++k) mean += normal[k];
  mean /= static_cast<double>(normal.size() - normal.size() / 2);
  EXPECT_NEAR(mean, 100.0 * 16 * pitch, 0.05 * 100.0 * 16 * pitch);
  // 4. Fracture ends at its strain limit here; results are in summary.json.
  EXPECT_NE(log.find("strain limit 0.05 reached"), std::string::npos) << log;
  const auto summary = slurp(r.dir / "summary.json");
  for (const char* k : {"\"fractal_dimension\"", "\"free_area_fraction\"", "\"crack_powders\"", "\"crack_clusters\"",
                        "\"fractal_fit_r2\"", "\"wall_seconds\""})
    EXPECT_NE(summary.find(k), std::string::npos) << k;
  // Where the cracks are: ten shares of the kept crack powders, summing to 1, the first
  // and last also as crack_bottom_fraction and crack_top_fraction.
  ASSERT_GT(crumble::test::json_number(summary, "crack_powders"), 0) << summary;  // 37 here
  {
    const auto at = summary.find("\"crack_height_profile\": [");
    ASSERT_NE(at, std::string::npos) << summary;
    std::vector<double> share;
    for (std::size_t q = summary.find('[', at) + 1; share.size() < 11;) {
      std::size_t used = 0;
      share.push_back(std::stod(summary.substr(q), &used));
      q += used;
      if (summary[q] == ']') break;
      q += 2;  // ", "
    }
    ASSERT_EQ(share.size(), 10u);
    EXPECT_NEAR(std::accumulate(share.begin(), share.end(), 0.0), 1.0, 1e-12);
    EXPECT_EQ(crumble::test::json_number(summary, "crack_bottom_fraction"), share.front());
    EXPECT_EQ(crumble::test::json_number(summary, "crack_top_fraction"), share.back());
  }
  EXPECT_TRUE(fs::exists(r.dir / "crack_map.png"));
  EXPECT_TRUE(fs::exists(r.dir / "snapshots.pvd"));
}

double last_strain(const Table& t, const std::string& stage) {
  double s = 0;
  for (const auto& row : t.rows)
    if (row[t.col("stage")] == stage) s = std::stod(row[t.col("strain")]);
  return s;
}

TEST(Experiment, RampedGrayVelocityChangesAtTheSetRate) {
  // ramp_strain: a change of the gray's velocity by V_e takes n = ramp_strain H / (V_e dt)
  // steps, in the relaxation's turns and from the relaxation's -V_e to the fracture's +V_e.
  const double V = 0.16, ramp = 0.004;
  const auto r = run_in_process("ramp", small_case,
                                {"stage.relax.ramp_strain=" + std::to_string(ramp),
                                 "stage.fracture.ramp_strain=" + std::to_string(ramp), "stage.relax.cycles=0.5"});
  const auto log = slurp(r.dir / "log.txt");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(take strain 0\.004 \((\d+) steps\))"))) << log;
  const double n = std::stod(m[1]);
  EXPECT_NE(log.find("reached from -0.16 m/s"), std::string::npos) << log;
  const auto t = read_csv(r.dir / "timeseries.csv");
  const auto cs = t.col("stage"), cdx = t.col("gray_dx"), ct = t.col("time"), cstrain = t.col("strain");
  for (const char* stage : {"relax", "fracture"}) {
    std::vector<double> v;  // mean velocity over each 100-step interval
    double smax = -1;
    for (std::size_t k = 1; k < t.rows.size(); ++k) {
      const auto &a = t.rows[k - 1], &b = t.rows[k];
      if (a[cs] != stage || b[cs] != stage) continue;
      v.push_back((std::stod(b[cdx]) - std::stod(a[cdx])) / (std::stod(b[ct]) - std::stod(a[ct])));
      smax = std::max(smax, std::stod(b[cstrain]));
    }
    ASSERT_GT(v.size(), 20u) << stage;
    double worst = 0;
    for (std::size_t k = 1; k < v.size(); ++k) worst = std::max(worst, std::fabs(v[k] - v[k - 1]));
    // At once, one interval would jump by 2 V_e; ramped, at most V_e per n steps. (The
    // fracture measures its own height, within a few per cent of the relaxation's.)
    EXPECT_LT(worst, 1.1 * V * 100.0 / n) << stage;
    EXPECT_GT(worst, 0.8 * V * 100.0 / n) << stage;
    // The last interval at the full speed. timeseries.csv's time (9 digits) and gray_dx
    // (8) give this mean to about 1e-5 of V (the portable build missed 1e-6 m/s by 7%);
    // one ramp interval changes it by V 100 / n, some per cent of V.
    EXPECT_NEAR(v.back(), std::string(stage) == "relax" ? -V : V, 1e-4 * V) << stage;
    if (std::string(stage) == "relax") {
      // Each turn starts its stopping distance early: the gray stops at gamma_0 and the
      // half cycle ends back at 0.
      EXPECT_NEAR(smax, 2.35e-2, 0.01 * 2.35e-2);
      EXPECT_NEAR(last_strain(t, "relax"), 0.0, 0.02 * 2.35e-2);  // the last row: up to 100 steps early
    }
  }
}

TEST(Experiment, PressureRampsFromTheLoadBefore) {
  // pressure_ramp: the gray's pressure goes linearly from the load before the stage (the
  // compression's P_e = 25, then P_0 = 100) to the stage's (P_0, then P_1 = 10) over n steps.
  ::Run r{parse_config(small_case, "case.toml", "."), scratch("pressure_ramp")};
  apply_override(r.ps, "stage.relax.pressure_ramp=0.004");
  apply_override(r.ps, "stage.fracture.pressure_ramp=0.004");
  Log l((r.dir / "log.txt").string(), true);
  Experiment x(r.ps, r.dir.string(), l);
  ASSERT_EQ(x.run(-1, true), 0);  // compression
  const auto ramp_n = [&](const char* stage) {
    std::smatch m;
    const auto log = slurp(r.dir / "log.txt");
    const std::regex re(std::string("stage ") + stage + R"(: .* over strain 0\.004 \((\d+) steps\) to )");
    EXPECT_TRUE(std::regex_search(log, m, re)) << log;
    return m.empty() ? 1.0 : std::stod(m[1]);
  };
  ASSERT_EQ(x.run(300), 0);  // the relaxation's steps 0..299
  const double nr = ramp_n("relax");
  ASSERT_GT(nr, 300.0);
  EXPECT_NEAR(x.engine().rigid.pressure, 25.0 + 75.0 * 299.0 / nr, 75.0 * 300.0 / (nr * nr));  // n printed rounded
  ASSERT_EQ(x.run(-1, true), 0);  // the rest of the relaxation: at P_0
  EXPECT_EQ(x.engine().rigid.pressure, 100.0);
  ASSERT_EQ(x.run(300), 0);
  const double nf = ramp_n("fracture");
  EXPECT_NEAR(x.engine().rigid.pressure, 100.0 - 90.0 * 299.0 / nf, 90.0 * 300.0 / (nf * nf));
  ASSERT_EQ(x.run(), 0);
  EXPECT_EQ(x.engine().rigid.pressure, 10.0);
}

TEST(Experiment, RampedRelaxationContinuesExactlyFromAMidStageCheckpoint) {
  // The ramped turns follow the path travelled, and the pressure ramps start from the
  // load before the stage: the checkpoint keeps both.
  const std::vector<std::string> sets = {"stage.relax.ramp_strain=0.004", "stage.fracture.ramp_strain=0.004",
                                         "stage.relax.pressure_ramp=0.004", "stage.fracture.pressure_ramp=0.004",
                                         "output.checkpoint_every=1000"};
  const auto full = run_in_process("ramp_full", small_case, sets);
  std::smatch m;
  const auto log = slurp(full.dir / "log.txt");
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(stage compress ended: .* after (\d+) steps)"))) << log;
  const std::int64_t compress = std::stoll(m[1]);
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(stage relax ended: .* after (\d+) steps)"))) << log;
  const std::int64_t relax = std::stoll(m[1]);
  ::Run cut{parse_config(small_case, "case.toml", "."), scratch("ramp_cut")};
  for (const auto& s : sets) apply_override(cut.ps, s);
  {
    Log l((cut.dir / "log.txt").string(), true);
    Experiment x(cut.ps, cut.dir.string(), l);
    ASSERT_EQ(x.run(compress + relax / 2 + 500), 0);  // stops in the relaxation, past a checkpoint
    ASSERT_FALSE(x.finished());
  }
  Log l((cut.dir / "log2.txt").string(), true);
  Experiment x = Experiment::resume(cut.ps, cut.dir.string(), l);
  ASSERT_GT(x.engine().step_count, compress);
  ASSERT_EQ(x.run(), 0);
  EXPECT_EQ(slurp(full.dir / "timeseries.csv"), slurp(cut.dir / "timeseries.csv"));
  const std::string a = end_fracture_dump(full.dir), b = end_fracture_dump(cut.dir);  // 17 digits
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "final state differs after a stop and resume in the ramped relaxation";
}

TEST(Experiment, HoldHeightKeepsTheGrayLayerAtItsHeight) {
  // hold_height (diagnostic): the gray layer does not move in y during that stage, and
  // moves again, under P_1, in the next.
  const auto r = run_in_process("hold", small_case, {"stage.relax.hold_height=true"});
  const auto t = read_csv(r.dir / "timeseries.csv");
  const auto cs = t.col("stage"), cdy = t.col("gray_dy");
  std::size_t relax = 0;
  double fracture_max = 0;
  for (const auto& row : t.rows) {
    if (row[cs] == "relax") {
      ++relax;
      EXPECT_EQ(std::stod(row[cdy]), 0.0);
    }
    if (row[cs] == "fracture") fracture_max = std::max(fracture_max, std::fabs(std::stod(row[cdy])));
  }
  EXPECT_GT(relax, 10u);
  EXPECT_GT(fracture_max, 0.0);  // free again: the load drops from the relaxation's to P_1
  EXPECT_NE(slurp(r.dir / "log.txt").find("stage relax: the gray layer held at its height"), std::string::npos);
}

TEST(Experiment, SplitDriveMovesBothLayersAtHalfTheRelativeSpeed) {
  // boundary.split_drive (diagnostic): black at -v/2, gray at +v/2; the strain is the
  // relative displacement over the height, so the triangle wave still reaches gamma_0
  // while the gray itself goes half as far.
  const auto one = run_in_process("split_off", small_case);
  const auto two = run_in_process("split_on", small_case, {"boundary.split_drive=true"});
  auto peak = [](const fs::path& dir, double& strain, double& dx) {
    const auto t = read_csv(dir / "timeseries.csv");
    strain = dx = 0;
    for (const auto& row : t.rows)
      if (row[t.col("stage")] == "relax" && std::stod(row[t.col("strain")]) > strain) {
        strain = std::stod(row[t.col("strain")]);
        dx = std::stod(row[t.col("gray_dx")]);
      }
  };
  double s1, d1, s2, d2;
  peak(one.dir, s1, d1);
  peak(two.dir, s2, d2);
  EXPECT_NEAR(s1, 2.35e-2, 0.02 * 2.35e-2);
  EXPECT_NEAR(s2, 2.35e-2, 0.02 * 2.35e-2);
  EXPECT_NEAR(d2 / s2, 0.5 * d1 / s1, 0.01 * d1 / s1);  // gray displacement per strain: half
}

TEST(Experiment, FractureEndsByTheShearDropCriterion) {
  // drop_fraction close to 1: the first window below 0.99 of the peak held over a tiny
  // strain ends the stage by the fracture criterion, well before the strain limit.
  const auto r = run_in_process("drop", small_case,
                                {"stage.fracture.drop_fraction=0.99", "stage.fracture.hold_strain=0.001",
                                 "stage.fracture.window=200", "stage.fracture.max_strain=0.2"});
  const auto log = slurp(r.dir / "log.txt");
  EXPECT_NE(log.find("stage fracture ended: fractured"), std::string::npos) << log;
}

// Reading 6 (docs/fidelity.md): the crack analysis every progress_strain of the fracture
// into fracture_progress.csv, and its last row, at the stage's end, equals summary.json.
TEST(Experiment, FractureProgressRowsEveryStrainStepLastOneIsTheSummary) {
  const auto r = run_in_process("progress", small_case, {"analysis.progress_strain=0.01", "stage.fracture.end=\"strain\""});
  const auto t = read_csv(r.dir / "fracture_progress.csv");
  ASSERT_GE(t.rows.size(), 6u);
  ASSERT_LE(t.rows.size(), 7u);  // strain 0, 0.01, ..., 0.05, and the end unless it fell on a row
  const auto cs = t.col("strain"), cstep = t.col("step"), cb = t.col("broken_contacts"), ck = t.col("crack_powders"),
             cd = t.col("fractal_dimension"), cf = t.col("fractured");
  EXPECT_EQ(std::stod(t.rows[0][cs]), 0.0);
  EXPECT_EQ(t.rows[0][cb], "0");
  for (std::size_t k = 1; k < t.rows.size(); ++k) {
    EXPECT_GT(std::stoll(t.rows[k][cstep]), std::stoll(t.rows[k - 1][cstep]));
    if (k <= 5) {
      EXPECT_NEAR(std::stod(t.rows[k][cs]), 0.01 * static_cast<double>(k), 1e-4) << k;
    }
    EXPECT_EQ(t.rows[k][cf], "0");  // the default drop criterion never held here (summary: null)
  }
  EXPECT_NEAR(std::stod(t.rows.back()[cs]), 0.05, 1e-4);
  const auto summary = slurp(r.dir / "summary.json");
  EXPECT_NE(summary.find("\"crack_powders\": " + t.rows.back()[ck] + ","), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"fractured_at_strain\": null"), std::string::npos);
  if (!t.rows.back()[cd].empty()) {
    const auto at = summary.find("\"fractal_dimension\": ");
    ASSERT_NE(at, std::string::npos);
    EXPECT_NEAR(std::stod(summary.substr(at + 21)), std::stod(t.rows.back()[cd]), 1e-5);
  }
  // Where the crack powders are: empty before any, then shares in [0, 1], the last
  // row's those of summary.json.
  const auto cbot = t.col("crack_bottom_fraction"), ctop = t.col("crack_top_fraction");
  EXPECT_EQ(t.rows[0][cbot], "");
  ASSERT_GT(std::stoi(t.rows.back()[ck]), 0);
  for (const auto& row : t.rows) {
    if (std::stoi(row[ck]) == 0) continue;
    const double b = std::stod(row[cbot]), u = std::stod(row[ctop]);
    EXPECT_GE(b, 0.0);
    EXPECT_LE(b + u, 1.0 + 1e-12);
  }
  EXPECT_NEAR(crumble::test::json_number(summary, "crack_bottom_fraction"), std::stod(t.rows.back()[cbot]), 1e-5);
  EXPECT_NEAR(crumble::test::json_number(summary, "crack_top_fraction"), std::stod(t.rows.back()[ctop]), 1e-5);
  // The non-affine motion since the row before: none in the first row, then a median of
  // D2_min >= 0 and below its 95th percentile, a share in [0, 1].
  const auto cm = t.col("d2min_mean"), cmed = t.col("d2min_median"), cp = t.col("d2min_p95"),
             cr = t.col("rearranging_fraction");
  EXPECT_EQ(t.rows[0][cm], "");
  for (std::size_t k = 1; k < t.rows.size(); ++k) {
    ASSERT_NE(t.rows[k][cm], "") << k;
    EXPECT_GE(std::stod(t.rows[k][cmed]), 0.0);
    EXPECT_LE(std::stod(t.rows[k][cmed]), std::stod(t.rows[k][cp]));
    EXPECT_GE(std::stod(t.rows[k][cr]), 0.0);
    EXPECT_LE(std::stod(t.rows[k][cr]), 1.0);
  }
  // The summary's windows: the relaxation, before the peak and the whole fracture.
  for (const char* w : {"relax", "prepeak", "fracture"}) {
    const std::string key = std::string("d2min_") + w + "_median";
    EXPECT_GE(crumble::test::json_number(summary, key), 0.0) << key;
  }
  EXPECT_EQ(crumble::test::json_number(summary, "isostatic_coordination"), 3.0);  // mu = 0.1: frictional
}

// stage.fracture.end: "drop" stops when the drop criterion holds; "strain" runs on to
// max_strain with the same history up to there and records the strain it held at.
TEST(Experiment, FractureEndStrainRunsOnAndRecordsTheDrop) {
  const std::vector<std::string> drop = {"stage.fracture.drop_fraction=0.99", "stage.fracture.hold_strain=0.001",
                                         "stage.fracture.window=200", "stage.fracture.max_strain=0.05"};
  auto strain_sets = drop;
  strain_sets.push_back("stage.fracture.end=\"strain\"");
  const auto a = run_in_process("end_drop", small_case, drop);
  const auto b = run_in_process("end_strain", small_case, strain_sets);
  const auto number = crumble::test::json_number;
  const auto sa = slurp(a.dir / "summary.json"), sb = slurp(b.dir / "summary.json");
  const double fa = number(sa, "fractured_at_strain"), fb = number(sb, "fractured_at_strain");
  EXPECT_GT(fa, 0.0);
  EXPECT_LT(fa, 0.05);
  EXPECT_EQ(fa, fb);  // the same steps up to the drop
  // The peak up to the drop is the same; running on can only find a later, higher one.
  EXPECT_GE(number(sb, "peak_shear_strain"), number(sa, "peak_shear_strain"));
  EXPECT_NE(slurp(a.dir / "log.txt").find("stage fracture ended: fractured"), std::string::npos);
  EXPECT_NE(slurp(b.dir / "log.txt").find("stage fracture ended: strain limit 0.05 reached"), std::string::npos);
  // The progress rows flag the drop from its strain on.
  const auto t = read_csv(b.dir / "fracture_progress.csv");
  for (const auto& row : t.rows)
    EXPECT_EQ(row[t.col("fractured")], std::stod(row[t.col("strain")]) >= fa ? "1" : "0") << row[t.col("strain")];
}

// A fracture right after the compression (no relaxation) picks the layers itself and
// starts from the contacts the compression left outside them (once: none, as the
// rebuild that drops the pairs inside the layers had cleared the touching flags).
TEST(Experiment, FractureRightAfterCompressionStartsFromItsContacts) {
  std::string toml = small_case;
  const std::string relax = "[[stage]]\ntype = \"relax\"\ncycles = 1\n";
  ASSERT_NE(toml.find(relax), std::string::npos);
  toml.erase(toml.find(relax), relax.size());
  const auto r = run_in_process("no_relax", toml);
  const auto log = slurp(r.dir / "log.txt");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("after compression: .* (\\d+) contacts"))) << log;
  const double compressed = std::stod(m[1]);
  const auto s = slurp(r.dir / "summary.json");
  const double initial = crumble::test::json_number(s, "initial_contacts");
  // About half the packing lies outside the two layers of 2 diameters each.
  EXPECT_GT(initial, 0.3 * compressed) << log;
  EXPECT_LT(initial, compressed) << log;
  EXPECT_GT(crumble::test::json_number(s, "broken_contacts"), 0.0);
}

// Each stage records its neighbour-list rebuilds (summary.json and the log): the loose
// grid compacts (many), the shear stages start with the layers' rebuild (at least one).
TEST(Experiment, StagesRecordTheirListRebuilds) {
  const auto r = run_in_process("rebuilds", small_case);
  const auto s = slurp(r.dir / "summary.json");
  const std::regex stage("\"type\": \"(\\w+)\", \"steps\": (\\d+),[^}]*\"rebuilds\": (\\d+)");
  int n = 0;
  for (std::sregex_iterator it(s.begin(), s.end(), stage), end; it != end; ++it, ++n) {
    const auto steps = std::stoll((*it)[2]), rebuilds = std::stoll((*it)[3]);
    EXPECT_GE(rebuilds, (*it)[1] == "compress" ? 10 : 1) << (*it)[1];
    EXPECT_LT(rebuilds, steps / 5) << (*it)[1];
  }
  EXPECT_EQ(n, 3) << s;
  EXPECT_NE(slurp(r.dir / "log.txt").find(" list rebuilds)"), std::string::npos);
}

// Reading 6 (docs/fidelity.md): the saturation end stops at the first count of the kept
// crack powders that grew by at most saturation_growth of itself over saturation_strain,
// the rule tools/readings_report.py applies to the progress rows of a run that ran on.
TEST(Experiment, FractureSaturationEndIsTheFirstSaturatedProgressRow) {
  const std::vector<std::string> common = {"analysis.progress_strain=0.005", "stage.fracture.saturation_every=0.005",
                                           "stage.fracture.saturation_strain=0.015",
                                           "stage.fracture.saturation_growth=0.05", "stage.fracture.max_strain=0.1",
                                           "stage.fracture.hold_strain=10"};  // the drop can never hold
  auto with = [&](const std::string& end) {
    auto s = common;
    s.push_back("stage.fracture.end=\"" + end + "\"");
    return s;
  };
  const auto all = run_in_process("sat_strain", small_case, with("strain"));
  const auto t = read_csv(all.dir / "fracture_progress.csv");
  const auto cs = t.col("strain"), ck = t.col("crack_powders");
  // The rule on the rows (every 0.005 of strain: the row three back is 0.015 earlier).
  std::size_t first = 0;
  for (std::size_t k = 3; k < t.rows.size() && !first; ++k) {
    const double c = std::stod(t.rows[k][ck]), before = std::stod(t.rows[k - 3][ck]);
    if (c > 0 && c - before <= 0.05 * c) first = k;
  }
  ASSERT_GT(first, 3u) << "no saturation inside the run: the test needs a case that saturates";
  const double at = std::stod(t.rows[first][cs]);
  ASSERT_LT(at, 0.095);
  const auto number = crumble::test::json_number;
  const auto sa = slurp(all.dir / "summary.json");
  EXPECT_NEAR(number(sa, "saturated_at_strain"), at, 1e-9);
  EXPECT_NE(slurp(all.dir / "log.txt").find("stage fracture ended: strain limit 0.1 reached"), std::string::npos);

  // end = "saturation": the same steps up to there, stopped at that row.
  const auto sat = run_in_process("sat_end", small_case, with("saturation"));
  const auto ss = slurp(sat.dir / "summary.json");
  EXPECT_NEAR(number(ss, "saturated_at_strain"), at, 1e-9);
  EXPECT_EQ(number(ss, "crack_powders"), std::stod(t.rows[first][ck]));
  const auto ts = read_csv(sat.dir / "fracture_progress.csv");
  EXPECT_EQ(ts.rows.size(), first + 1);  // no extra row: the stage ended on one
  EXPECT_NE(slurp(sat.dir / "log.txt").find("stage fracture ended: saturated"), std::string::npos);

  // end = "drop_or_saturation": whichever comes first; here the drop cannot hold.
  EXPECT_NE(sa.find("\"fractured_at_strain\": null"), std::string::npos);
  const auto either = run_in_process("sat_either", small_case, with("drop_or_saturation"));
  EXPECT_EQ(number(slurp(either.dir / "summary.json"), "steps"), number(ss, "steps"));
}

// The saturation counts are part of the checkpoint: stopped between the count the rule
// compares with and the count that saturates, the resumed run ends where the whole one did.
TEST(Experiment, SaturationCountsSurviveAStopAndResume) {
  const std::vector<std::string> sets = {"analysis.progress_strain=0.005", "stage.fracture.saturation_every=0.005",
                                         "stage.fracture.saturation_strain=0.015",
                                         "stage.fracture.saturation_growth=0.05", "stage.fracture.max_strain=0.1",
                                         "stage.fracture.end=\"saturation\""};
  const auto whole = run_in_process("sat_whole", small_case, sets);
  const auto number = crumble::test::json_number;
  const auto sw = slurp(whole.dir / "summary.json");
  const auto steps = static_cast<std::int64_t>(number(sw, "steps"));
  const double at = number(sw, "saturated_at_strain");
  ASSERT_GT(at, 0.03);  // the window (0.015) lies inside the stage, not at its start
  // Stop 0.01 of strain before the saturating count: past the count 0.015 before it.
  const auto t = read_csv(whole.dir / "fracture_progress.csv");
  const auto cstep = t.col("step");
  const std::int64_t per = std::stoll(t.rows[2][cstep]) - std::stoll(t.rows[1][cstep]);  // steps per 0.005
  const std::int64_t stop = steps - 2 * per + 7;
  const struct { ParamSet ps; fs::path dir; } cut{whole.ps, scratch("sat_cut")};
  {
    Log log((cut.dir / "log.txt").string(), true);
    Experiment x(cut.ps, cut.dir.string(), log);
    ASSERT_EQ(x.run(stop), 0);
    request_stop(SIGTERM);
    EXPECT_EQ(x.run(), 128 + SIGTERM);
    clear_stop();
  }
  {
    Log log((cut.dir / "log.txt").string(), true);
    auto y = Experiment::resume(cut.ps, cut.dir.string(), log);
    ASSERT_EQ(y.run(), 0);
  }
  const auto sc = slurp(cut.dir / "summary.json");
  EXPECT_EQ(number(sc, "steps"), number(sw, "steps"));
  EXPECT_EQ(number(sc, "saturated_at_strain"), at);
  EXPECT_EQ(number(sc, "crack_powders"), number(sw, "crack_powders"));
}

// ... and with a drop that comes first, "drop_or_saturation" stops at the drop.
TEST(Experiment, FractureDropOrSaturationStopsAtTheEarlierOfTheTwo) {
  const std::vector<std::string> drop = {"stage.fracture.drop_fraction=0.99", "stage.fracture.hold_strain=0.001",
                                         "stage.fracture.window=200", "stage.fracture.end=\"drop_or_saturation\""};
  const auto a = run_in_process("either_drop", small_case, drop);
  const auto s = slurp(a.dir / "summary.json");
  const double fa = crumble::test::json_number(s, "fractured_at_strain");
  EXPECT_GT(fa, 0.0);
  EXPECT_LT(fa, 0.05);
  EXPECT_NE(slurp(a.dir / "log.txt").find("stage fracture ended: fractured"), std::string::npos);
}

// A saturation window shorter than the counting interval is refused, naming both keys.
TEST(Experiment, SaturationWindowShorterThanItsIntervalIsAConfigError) {
  ParamSet ps = parse_config(small_case, "case.toml", ".");
  apply_override(ps, "stage.fracture.saturation_every=0.02");
  apply_override(ps, "stage.fracture.saturation_strain=0.01");
  try {
    validate_case(ps);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stage.fracture.saturation_strain = 0.01"), std::string::npos) << m;
    EXPECT_NE(m.find("stage.fracture.saturation_every"), std::string::npos) << m;
  }
}

TEST(Experiment, KilledAndResumedEqualsUninterrupted) {
  const auto base = scratch("restart");
  std::ofstream(base / "case.toml") << small_case;
  const auto full = base / "full", cut = base / "cut";
  // Four relaxation cycles (about 1 s of wall time) leave time to kill the run inside that stage.
  const std::string longer = " --set stage.relax.cycles=4";
  ASSERT_EQ(sh("run " + (base / "case.toml").string() + " --out " + full.string() + " --threads 2" + longer).code, 0);
  // Start again, kill -9 once a checkpoint inside the relaxation exists, resume (with another thread count).
  const std::string cmd = std::string(CRUMBLE_BINARY) + " run " + (base / "case.toml").string() + " --out " +
                          cut.string() + longer + " --set output.checkpoint_every=3000 > /dev/null 2>&1 & echo $!";
  FILE* f = popen(cmd.c_str(), "r");
  long pid = 0;
  ASSERT_EQ(fscanf(f, "%ld", &pid), 1);
  pclose(f);
  // A periodic checkpoint newer than the compression's end: the run is inside the relaxation.
  auto in_relax = [&] {
    std::error_code ec;
    const auto a = fs::last_write_time(cut / "checkpoint_end_compress.bin", ec);
    if (ec) return false;
    const auto b = fs::last_write_time(cut / "checkpoint.bin", ec);
    return !ec && b > a && !fs::exists(cut / "checkpoint_end_relax.bin");
  };
  const auto t0 = std::chrono::steady_clock::now();
  while (!in_relax() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(::kill(static_cast<pid_t>(pid), SIGKILL), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_FALSE(fs::exists(cut / "summary.json")) << "the run finished before it was killed";
  ASSERT_FALSE(fs::exists(cut / "checkpoint_end_relax.bin")) << "killed after the relaxation, not inside it";
  const auto rr = sh("run --resume " + cut.string() + " --threads 1");
  ASSERT_EQ(rr.code, 0) << rr.out;
  // The final snapshots hold positions and velocities to 17 digits: equal text, equal bits.
  const std::string a = end_fracture_dump(full), b = end_fracture_dump(cut);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "final state differs after kill and resume";
  EXPECT_EQ(slurp(full / "timeseries.csv"), slurp(cut / "timeseries.csv"));
}

TEST(Experiment, ConfigErrorsStopBeforeWork) {
  const auto d = scratch("errors");
  auto expect_error = [&](const std::string& toml, const std::string& needle, const std::string& extra = "") {
    std::ofstream(d / "case.toml") << toml;
    const auto r = sh("run " + (d / "case.toml").string() + " --out " + (d / "out").string() + " " + extra);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << "expected '" << needle << "' in: " << r.out;
    EXPECT_FALSE(fs::exists(d / "out")) << "work started despite the error";
  };
  std::string c = small_case;
  expect_error(std::string(c).replace(c.find("nx = 16"), 7, "nz = 16"), "sample.nx");  // nearest valid name
  expect_error(std::string(c).replace(c.find("ny = 16"), 7, "ny = 4"), "sample.ny = 4 is too small");
  expect_error(std::string(c).replace(c.find("cycles = 1"), 10, "cycles = \"two\""), "stage.relax.cycles");
  expect_error(std::string(c).replace(c.find("delta = 1.0"), 11, "delta = 40.0"), "[0, 30]");
  expect_error(c, "stage.relax.wobble", "--set stage.relax.wobble=1");
  expect_error(std::string(c).replace(c.find("type = \"relax\""), 14, "type = \"relaxx\""), "unknown stage type");
}

TEST(Experiment, BlowUpNamesStepAndPowderAndKeepsCheckpoint) {
  const auto d = scratch("blowup");
  std::ofstream(d / "case.toml") << small_case;
  // A time step far above the contact period makes overlaps explode on the first impacts.
  const auto r = sh("run " + (d / "case.toml").string() + " --out " + (d / "out").string() +
                    " --set time.dt=2e-6 --set output.check_every=5 --set output.checkpoint_every=5");
  EXPECT_EQ(r.code, 1) << r.out;
  const auto log = slurp(d / "out" / "log.txt");
  EXPECT_NE(log.find("BLOW-UP at step 10 "), std::string::npos) << log;  // the check at step 5 passed
  EXPECT_NE(log.find("powders"), std::string::npos) << log;
  EXPECT_NE(log.find("time step"), std::string::npos) << log;  // the likely cause
  EXPECT_NE(log.find("The last good checkpoint is kept"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(d / "out" / "checkpoint.bin"));
  // Without a checkpoint before the blow-up the log must not claim one.
  const auto r2 = sh("run " + (d / "case.toml").string() + " --out " + (d / "out2").string() +
                     " --set time.dt=2e-6 --set output.check_every=5 --set output.checkpoint_every=1000");
  EXPECT_EQ(r2.code, 1) << r2.out;
  const auto log2 = slurp(d / "out2" / "log.txt");
  EXPECT_NE(log2.find("No checkpoint was written before it"), std::string::npos) << log2;
  EXPECT_EQ(log2.find("checkpoint is kept"), std::string::npos) << log2;
  EXPECT_FALSE(fs::exists(d / "out2" / "checkpoint.bin"));
}

// time.look_ahead (the default) against a run without it: the force pass's look-ahead
// gives the same bits through all three stages (compression against a wall, relaxation
// and fracture with the layers), and the affine compression, whose remap moves the
// powders between steps, runs without it.
TEST(Experiment, LookAheadGivesTheSameRunAsWithout) {
  for (const std::string mode : {"piston", "affine"}) {
    SCOPED_TRACE(mode);
    const std::vector<std::string> m = {"stage.compress.mode=\"" + mode + "\""};
    auto with = m, without = m;
    without.push_back("time.look_ahead=false");
    const auto a = run_in_process("ahead_" + mode, small_case, with);
    const auto b = run_in_process("plain_" + mode, small_case, without);
    const std::string ts = slurp(a.dir / "timeseries.csv");
    EXPECT_GT(ts.size(), 1000u);
    EXPECT_EQ(ts, slurp(b.dir / "timeseries.csv"));
    EXPECT_EQ(slurp(a.dir / "fracture_progress.csv"), slurp(b.dir / "fracture_progress.csv"));
    const std::string dump = end_fracture_dump(a.dir);
    ASSERT_FALSE(dump.empty());
    EXPECT_TRUE(dump == end_fracture_dump(b.dir)) << "final states differ";
  }
}
