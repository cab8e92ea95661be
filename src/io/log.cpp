#include "io/log.hpp"

namespace crumble {

Log::Log(const std::string& path, bool q) : quiet(q), f_(std::fopen(path.c_str(), "a")) {}

Log::~Log() {
  if (f_) std::fclose(f_);
}

void Log::line(const std::string& s) {
  if (f_) {
    fmt::print(f_, "{}\n", s);
    std::fflush(f_);
  }
  if (!quiet) fmt::print(stderr, "{}\n", s);
}

}  // namespace crumble
