// One writer per run directory: the lock on DIR/.lock, its refusal and its release.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/parameters.hpp"
#include "io/run_lock.hpp"

using namespace crumble;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("crumble_run_lock_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}
}  // namespace

TEST(RunDirLock, ASecondWriterIsRefusedNamingTheHolder) {
  const fs::path d = fresh_dir("second");
  {
    RunDirLock first(d.string());  // creates the directory
    EXPECT_EQ(slurp(d / ".lock"), std::to_string(::getpid()) + "\n");
    try {
      RunDirLock second(d.string());  // another open file: flock refuses it, even in one process
      FAIL() << "the second lock was granted";
    } catch (const ConfigError& e) {
      const std::string pid = std::to_string(::getpid());
      EXPECT_EQ(std::string(e.what()),
                "run directory '" + d.string() + "' is being written by another process (pid " + pid + ", which holds " +
                    (d / ".lock").string() + "); one writer per run directory: wait for it to end, or stop it (kill -TERM " +
                    pid + ") and continue with crumble run --resume " + d.string());
    }
  }
  // Released with its holder; the file stays and does not block.
  EXPECT_TRUE(fs::exists(d / ".lock"));
  EXPECT_NO_THROW(RunDirLock again(d.string()));
  fs::remove_all(d);
}

TEST(RunDirLock, TheLockFileCountsAsNothingAndSurvivesForce) {
  const fs::path d = fresh_dir("force");
  RunDirLock lock(d.string());
  EXPECT_TRUE(run_dir_is_empty(d.string()));
  fs::create_directories(d / "snapshots");
  std::ofstream(d / "config.toml") << "x\n";
  std::ofstream(d / "snapshots" / "a.vtu") << "x\n";
  EXPECT_FALSE(run_dir_is_empty(d.string()));
  clear_run_dir(d.string());
  EXPECT_TRUE(run_dir_is_empty(d.string()));
  EXPECT_TRUE(fs::exists(d / ".lock"));
  EXPECT_THROW(RunDirLock other(d.string()), ConfigError);  // still held through the clearing
  fs::remove_all(d);
}
