#pragma once
// Progress of a long stage: one updating line with percent and ETA on a terminal,
// plain periodic lines otherwise.
#include <chrono>
#include <cstdint>
#include <string>

namespace crumble {

class Progress {
 public:
  // total <= 0: unknown length (no percent or ETA, only counts). total_is_limit: the
  // stage usually ends before total steps, so the line shows the limit and the time to
  // it as "at most", without a percentage.
  Progress(std::string stage, std::int64_t total, std::int64_t plain_every = 0, bool total_is_limit = false);
  void update(std::int64_t done, const std::string& extra = "");
  void finish(const std::string& extra = "");
  // A limit that moves (the compression's settle restarts its own).
  void set_total(std::int64_t total) { total_ = total; }

 private:
  std::string stage_;
  std::int64_t total_, every_, last_ = 0;
  bool tty_, limit_;
  std::chrono::steady_clock::time_point t0_, last_print_;
};

}  // namespace crumble
