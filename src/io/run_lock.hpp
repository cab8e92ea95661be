#pragma once
// One writer per run directory: an exclusive flock(2) on DIR/.lock, held as long as the
// object lives. The kernel drops it when the holder dies, so a stale file never blocks.
#include <string>

namespace crumble {

inline constexpr const char* run_lock_name = ".lock";

class RunDirLock {
 public:
  // Creates DIR if needed and takes the lock at once (no waiting); throws ConfigError
  // naming the directory and the holder's pid when another process holds it.
  explicit RunDirLock(const std::string& dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  int fd_ = -1;
};

// DIR holds nothing but (possibly) its lock file.
bool run_dir_is_empty(const std::string& dir);
// Removes everything in DIR but its lock file (--force, under the lock).
void clear_run_dir(const std::string& dir);

}  // namespace crumble
