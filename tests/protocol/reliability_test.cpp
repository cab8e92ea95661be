// Nothing lost, nothing silently wrong (docs/reliability.md): a stop request in each
// stage writes a checkpoint of the current step and the resumed run ends with the same
// files, byte for byte, as an uninterrupted one; SIGTERM and SIGINT from outside give
// exit codes 143 and 130; a second signal ends the process at once; a damaged, foreign
// or newer checkpoint is refused with exit 2 and the run directory left as it was, the
// one before it offered and taken with --previous.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include <xxhash.h>

#include "core/stop_request.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/log.hpp"
#include "protocol/experiment.hpp"
#include "support/shell.hpp"

extern char** environ;

namespace fs = std::filesystem;
using namespace crumble;
using crumble::test::slurp;

namespace {
// About 36,000 steps in three stages; under a second.
const char* tiny_case = R"(
[sample]
nx = 10
ny = 10
delta = 1.0
seed = 3
[contact]
chi = 2.0
branch = "unloading"
[[stage]]
type = "compress"
settle = "none"  # the settle has tests of its own (compress_test.cpp); here it would double the stage
max_time = 0.0006
[[stage]]
type = "relax"
cycles = 0.5
gamma0 = 0.01
[[stage]]
type = "fracture"
max_strain = 0.01
[output]
timeseries_every = 100
checkpoint_every = 2000
snapshot_every = 5000
)";

fs::path scratch(const std::string& name) { return crumble::test::scratch_dir("crumble_rel", name); }

// Every output file but the log, the checkpoints (which hold wall-clock times) and the
// one-writer lock (the writer's pid), with
// the wall-clock fields of summary.json blanked.
std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel == "log.txt" || rel == "config.toml" || rel == ".lock" || e.path().extension() == ".bin") continue;
    std::string text = slurp(e.path());
    if (rel == "summary.json") text = std::regex_replace(text, std::regex("\"wall_seconds\": [^,\\n}]*"), "\"wall_seconds\": -");
    m[rel] = text;
  }
  return m;
}

// Every file of a directory with its content (to see that nothing changed), but the
// one-writer lock (io/run_lock.hpp), which each writer's attempt takes.
std::map<std::string, std::string> everything(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != ".lock") m[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return m;
}

void expect_same_outputs(const fs::path& ref, const fs::path& got, const std::string& what) {
  const auto a = outputs(ref), b = outputs(got);
  ASSERT_GT(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size()) << what;
  for (const auto& [name, text] : a) {
    const auto it = b.find(name);
    ASSERT_NE(it, b.end()) << what << ": " << name << " missing";
    EXPECT_TRUE(it->second == text) << what << ": " << name << " differs";
  }
}

struct Reference {
  ParamSet ps;
  fs::path dir;
  std::vector<std::int64_t> stage_steps;
};

const Reference& reference() {
  static const Reference r = [] {
    Reference x{parse_config(tiny_case, "tiny.toml", "."), scratch("reference"), {}};
    Log log((x.dir / "log.txt").string(), true);
    Experiment e(x.ps, x.dir.string(), log);
    EXPECT_EQ(e.run(), 0);
    for (const auto& d : e.state().done) x.stage_steps.push_back(d.steps);
    return x;
  }();
  return r;
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, args[0].c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// Rows of timeseries.csv whose stage column is `stage`.
bool has_rows_of(const fs::path& ts, const std::string& stage) {
  return slurp(ts).find("," + stage + ",") != std::string::npos;
}
}  // namespace

TEST(Reliability, StopInEachStageResumesToTheSameFiles) {
  const auto& ref = reference();
  ASSERT_EQ(ref.stage_steps.size(), 3u);
  std::int64_t before = 0;
  for (std::size_t s = 0; s < 3; ++s) {
    const std::int64_t at = before + ref.stage_steps[s] / 2 + 17;  // mid-stage, off the checkpoint grid
    before += ref.stage_steps[s];
    const auto dir = scratch("stop" + std::to_string(s));
    {
      Log log((dir / "log.txt").string(), true);
      Experiment x(ref.ps, dir.string(), log);
      ASSERT_EQ(x.run(at), 0);
      request_stop(SIGTERM);
      EXPECT_EQ(x.run(), 128 + SIGTERM);
      clear_stop();
      EXPECT_EQ(x.engine().step_count, at);
    }
    const auto log = slurp(dir / "log.txt");
    EXPECT_NE(log.find("interrupted at step " + std::to_string(at) + "; continue with crumble run --resume " +
                       dir.string()),
              std::string::npos)
        << log;
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
    {
      Log quiet;
      quiet.quiet = true;
      auto c = Experiment::load(ref.ps, dir.string(), "checkpoint.bin", quiet);
      EXPECT_EQ(c.engine().step_count, at);  // the checkpoint holds the step the stop came in
      EXPECT_EQ(c.state().stage, static_cast<std::int32_t>(s));
    }
    {
      Log log((dir / "log.txt").string(), true);
      auto y = Experiment::resume(ref.ps, dir.string(), log);
      ASSERT_EQ(y.run(), 0);
    }
    expect_same_outputs(ref.dir, dir, "stopped in stage " + std::to_string(s + 1));
  }
}

TEST(Reliability, StopAtTheStartOfAStageResumesToTheSameFiles) {
  // The stop comes just after a stage began (0 steps into it): for the relaxation that
  // is after the layers were picked and the pairs inside them dropped, a state the
  // checkpoint must hold consistently (once refused as "touching count" on resume).
  const auto& ref = reference();
  for (int s = 1; s < 3; ++s) {
    const auto dir = scratch("start" + std::to_string(s));
    {
      Log log((dir / "log.txt").string(), true);
      Experiment x(ref.ps, dir.string(), log);
      for (int k = 0; k < s; ++k) ASSERT_EQ(x.run(-1, true), 0);
      request_stop(SIGTERM);
      EXPECT_EQ(x.run(), 128 + SIGTERM);
      clear_stop();
    }
    const auto log = slurp(dir / "log.txt");
    EXPECT_NE(log.find(", 0 steps into it)"), std::string::npos) << log;
    {
      Log quiet;
      quiet.quiet = true;
      auto c = Experiment::load(ref.ps, dir.string(), "checkpoint.bin", quiet);
      EXPECT_EQ(c.state().stage, s);
      EXPECT_EQ(c.state().stage_step, 0);
      // The touching count and flags agree (the flags were all cleared by the rebuild).
      EXPECT_GT(c.engine().touching, 0u);
      EXPECT_EQ(c.engine().touching, c.engine().touching_pairs().size());
    }
    {
      Log log((dir / "log.txt").string(), true);
      auto y = Experiment::resume(ref.ps, dir.string(), log);
      ASSERT_EQ(y.run(), 0);
    }
    expect_same_outputs(ref.dir, dir, "stopped at the start of stage " + std::to_string(s + 1));
  }
}

TEST(Reliability, SigtermAndSigintFromOutsideStopCleanly) {
  const auto base = scratch("cli");
  std::string c = tiny_case;
  c.replace(c.find("cycles = 0.5"), 12, "cycles = 3");  // a relax stage of ~55,000 steps to be signalled in
  std::ofstream(base / "case.toml") << c;
  const std::string exe = CRUMBLE_BINARY;
  const auto full = base / "full", cut = base / "cut";
  ASSERT_EQ(crumble::test::crumble_cli("run " + (base / "case.toml").string() + " --out " + full.string() + " --threads 2").code, 0);
  for (int sig : {SIGTERM, SIGINT}) {
    fs::remove_all(cut);
    const pid_t pid = spawn({exe, "run", (base / "case.toml").string(), "--out", cut.string(), "--threads", "1"});
    const auto t0 = std::chrono::steady_clock::now();
    while (!has_rows_of(cut / "timeseries.csv", "relax") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_EQ(::kill(pid, sig), 0);
    int st = 0;
    ASSERT_EQ(waitpid(pid, &st, 0), pid);
    ASSERT_TRUE(WIFEXITED(st)) << "ended by a signal, not cleanly";
    EXPECT_EQ(WEXITSTATUS(st), 128 + sig);
    const auto log = slurp(cut / "log.txt");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(log, m, std::regex("interrupted at step (\\d+); continue with crumble run --resume " + cut.string())))
        << log;
    EXPECT_NE(log.find(sig == SIGTERM ? "SIGTERM received" : "SIGINT received"), std::string::npos) << log;
    ASSERT_FALSE(fs::exists(cut / "summary.json")) << "finished before the signal";
    const auto rr = crumble::test::crumble_cli("run --resume " + cut.string() + " --threads 2");
    ASSERT_EQ(rr.code, 0) << rr.out;
    EXPECT_NE(slurp(cut / "log.txt").find("resumed at step " + m[1].str()), std::string::npos);
    expect_same_outputs(full, cut, sig == SIGTERM ? "SIGTERM" : "SIGINT");
  }
}

TEST(Reliability, ASecondSignalStopsAtOnceARepeatWithinTheWindowDoesNot) {
  // One signal, or two in quick succession (a scheduler and the sweep both passing it on): a stop request.
  EXPECT_EXIT(
      {
        install_stop_handlers();
        ::raise(SIGTERM);
        ::raise(SIGTERM);
        std::_Exit(stop_requested() == SIGTERM ? 3 : 4);
      },
      testing::ExitedWithCode(3), "");
  // A second signal after the window: the process ends by it at once.
  EXPECT_EXIT(
      {
        install_stop_handlers();
        ::raise(SIGINT);
        std::this_thread::sleep_for(std::chrono::duration<double>(stop_repeat_window + 0.1));
        ::raise(SIGINT);
        std::_Exit(5);
      },
      testing::KilledBySignal(SIGINT), "");
}

TEST(Reliability, DamagedCheckpointIsRefusedAndThePreviousOneOffered) {
  const auto& ref = reference();
  const auto dir = scratch("damaged");
  const auto run = dir / "run";
  {
    // Stop it after the compression stage ended (checkpoint.bin and checkpoint.prev.bin both valid).
    fs::create_directories(run);
    std::ofstream(run / "config.toml") << to_toml(ref.ps);
    Log log((run / "log.txt").string(), true);
    Experiment x(ref.ps, run.string(), log);
    ASSERT_EQ(x.run(ref.stage_steps[0] + 3000 + 5), 0);  // checkpoints at 2000-step multiples
    request_stop(SIGTERM);
    ASSERT_EQ(x.run(), 143);
    clear_stop();
  }
  ASSERT_TRUE(fs::exists(run / "checkpoint.prev.bin"));
  const auto good = slurp(run / "checkpoint.bin");
  Log quiet;
  quiet.quiet = true;
  const auto prev_step = Experiment::load(ref.ps, run.string(), "checkpoint.prev.bin", quiet).engine().step_count;
  EXPECT_LT(prev_step, ref.stage_steps[0] + 3005);
  EXPECT_EQ(prev_step % 2000, 0);
  const std::string ck = (run / "checkpoint.bin").string();
  auto refused = [&](const std::string& content, const std::string& needle) {
    std::ofstream(ck, std::ios::binary | std::ios::trunc) << content;
    const auto before = everything(run);
    const auto r = crumble::test::crumble_cli("run --resume " + run.string());
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(ck), std::string::npos) << r.out;  // names the file
    EXPECT_NE(r.out.find(needle), std::string::npos) << "expected '" << needle << "' in " << r.out;
    EXPECT_NE(r.out.find("checkpoint.prev.bin (step " + std::to_string(prev_step) + "), is intact"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("--resume " + run.string() + " --previous"), std::string::npos) << r.out;
    EXPECT_TRUE(everything(run) == before) << "the run directory changed";
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;  // one bit in the middle
  refused(flipped, "checksum mismatch");
  refused(good.substr(0, good.size() - 100), "truncated");
  refused(slurp(ref.dir / "crack_map.png"), "not a crumble checkpoint");
  std::string newer = good;
  newer[8] = static_cast<char>(checkpoint_format_version + 1);  // with a matching checksum: a newer crumble's file
  const std::uint64_t sum = XXH3_64bits(newer.data(), newer.size() - 8);
  std::memcpy(newer.data() + newer.size() - 8, &sum, 8);
  refused(newer, "written by a newer crumble");
  refused("CRMBCKP1" + good.substr(24), "format version 1");
  // --previous continues from the one before; the run ends with the reference's files.
  std::ofstream(ck, std::ios::binary | std::ios::trunc) << flipped;
  const auto r = crumble::test::crumble_cli("run --resume " + run.string() + " --previous");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(slurp(run / "checkpoint.rejected.bin") == flipped);
  EXPECT_NE(slurp(run / "log.txt").find("resumed at step " + std::to_string(prev_step)), std::string::npos);
  expect_same_outputs(ref.dir, run, "resumed from the previous checkpoint");
  // analyze refuses a damaged end checkpoint with exit 2 and changes nothing.
  std::string end = slurp(run / "checkpoint_end_fracture.bin");
  end[end.size() / 3] ^= 1;
  std::ofstream(run / "checkpoint_end_fracture.bin", std::ios::binary | std::ios::trunc) << end;
  const auto before = everything(run);
  const auto a = crumble::test::crumble_cli("analyze " + run.string());
  EXPECT_EQ(a.code, 2) << a.out;
  EXPECT_NE(a.out.find("checkpoint_end_fracture.bin: damaged: checksum mismatch"), std::string::npos) << a.out;
  EXPECT_TRUE(everything(run) == before);
}

// Checkpoint format 2 (crumble of commit d08f269) is still read: its end-of-fracture
// checkpoint loads, and its mid-fracture checkpoint resumes to the very state the old
// build reached (same engine), with the summary's step count and crack powders.
TEST(Reliability, FormatTwoCheckpointsStillLoadAndResumeToTheOldResult) {
  const fs::path src = fs::path(CRUMBLE_TEST_DATA) / "checkpoint_v2";
  const auto dir = scratch("v2");
  for (const char* f : {"config.toml", "checkpoint.bin", "checkpoint_end_fracture.bin", "timeseries.csv"})
    fs::copy_file(src / f, dir / f);
  const auto old = slurp(src / "summary.json");
  const auto number = crumble::test::json_number;
  {
    const ParamSet ps = load_config((dir / "config.toml").string());
    Log quiet;
    quiet.quiet = true;
    auto end = Experiment::load(ps, dir.string(), "checkpoint_end_fracture.bin", quiet);
    EXPECT_EQ(end.engine().step_count, number(old, "steps"));
    EXPECT_TRUE(end.finished());
    auto mid = Experiment::load(ps, dir.string(), "checkpoint.bin", quiet);
    EXPECT_EQ(mid.state().stage, 2);
    EXPECT_TRUE(mid.state().begun);
  }
  const auto r = crumble::test::crumble_cli("run --resume " + dir.string() + " --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto now = slurp(dir / "summary.json");
  EXPECT_EQ(number(now, "steps"), number(old, "steps"));
  EXPECT_EQ(number(now, "crack_powders"), number(old, "crack_powders"));
  // A format-2 checkpoint holds no rebuild counts: its stages, also the fracture resumed
  // from it, say so instead of counting from a start they do not know.
  const auto fracture = now.find("\"type\": \"fracture\"");
  ASSERT_NE(fracture, std::string::npos) << now;
  const auto rebuilds = now.find("\"rebuilds\": ", fracture);
  ASSERT_NE(rebuilds, std::string::npos) << now;
  EXPECT_EQ(now.substr(rebuilds + 12, 4), "null") << now;
  std::string dump;
  for (const auto& e : fs::directory_iterator(dir / "snapshots"))
    if (e.path().filename().string().rfind("end_fracture", 0) == 0 && e.path().extension() == ".dump")
      dump = slurp(e.path());
  // The atoms' columns after the id (the old build numbered ids from 0, this one from 1).
  [[maybe_unused]] auto atoms = [](const std::string& text) {
    std::istringstream in(text.substr(text.find("ITEM: ATOMS")));
    std::string line, out;
    std::getline(in, line);
    while (std::getline(in, line)) out += line.substr(line.find(' ')) + "\n";
    return out;
  };
  ASSERT_FALSE(dump.empty());
#if !defined(__SANITIZE_ADDRESS__) && CRUMBLE_NATIVE_BUILD
  // The fixture came from a release build: the same bits need the same compiler flags
  // (the sanitizer build, RelWithDebInfo, and the portable build, whose code outside the
  // pair loop has no FMA, give other bits; steps and cracks agree).
  EXPECT_TRUE(atoms(dump) == atoms(slurp(src / "end_fracture.dump"))) << "resumed state differs from the old build's";
#endif
}
