#include "io/trajectory_csv.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace crumble {

TrajectoryCsv::TrajectoryCsv(const std::string& path, bool append) : f_(std::fopen(path.c_str(), append ? "a" : "w")) {
  if (!f_) throw std::runtime_error(fmt::format("cannot write '{}'", path));
  if (!append) fmt::print(f_, "step,time,id,x,y,vx,vy,omega\n");
}

TrajectoryCsv::~TrajectoryCsv() {
  if (f_) std::fclose(f_);
}

void TrajectoryCsv::write(std::int64_t step, double time, const Particles& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  for (const std::size_t i : order)
    fmt::print(f_, "{},{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", step, time, p.id[i], p.x[i], p.y[i],
               p.vx[i], p.vy[i], p.omega[i]);
  std::fflush(f_);
}

}  // namespace crumble
