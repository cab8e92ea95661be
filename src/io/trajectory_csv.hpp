#pragma once
// trajectory.csv: step,time,id,x,y,vx,vy,omega, rows sorted by id within a step.
#include <cstdio>
#include <string>

#include "core/particles.hpp"

namespace crumble {

class TrajectoryCsv {
 public:
  // append: continue an existing file (resume) without writing the header again.
  explicit TrajectoryCsv(const std::string& path, bool append = false);
  ~TrajectoryCsv();
  TrajectoryCsv(const TrajectoryCsv&) = delete;
  TrajectoryCsv& operator=(const TrajectoryCsv&) = delete;
  void write(std::int64_t step, double time, const Particles& p);

 private:
  std::FILE* f_ = nullptr;
};

}  // namespace crumble
