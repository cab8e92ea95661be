#pragma once
// Run log: every line to log.txt and to stderr (unless quiet).
#include <cstdio>
#include <string>

#include <fmt/format.h>

namespace crumble {

class Log {
 public:
  Log() = default;
  explicit Log(const std::string& path, bool quiet = false);
  ~Log();
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;
  void line(const std::string& s);
  template <class... A>
  void info(fmt::format_string<A...> f, A&&... a) {
    line(fmt::format(f, std::forward<A>(a)...));
  }
  bool quiet = false;

 private:
  std::FILE* f_ = nullptr;
};

}  // namespace crumble
