#include "io/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace crumble {

Progress::Progress(std::string stage, std::int64_t total, std::int64_t plain_every, bool total_is_limit)
    : stage_(std::move(stage)),
      total_(total),
      every_(plain_every),
      tty_(isatty(fileno(stderr)) != 0),
      limit_(total_is_limit),
      t0_(std::chrono::steady_clock::now()),
      last_print_(t0_) {}

static std::string hms(double s) {
  if (!(s >= 0) || s > 1e8) return "?";
  const long t = static_cast<long>(s + 0.5);
  return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}

void Progress::update(std::int64_t done, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const bool due = tty_ ? since > 0.25 : (every_ > 0 ? done - last_ >= every_ : since > 10.0);
  if (!due) return;
  last_print_ = now;
  last_ = done;
  const double el = std::chrono::duration<double>(now - t0_).count();
  std::string s;
  if (total_ > 0) {
    const double f = static_cast<double>(done) / static_cast<double>(total_);
    const std::string left = f > 0 ? hms(el * (1.0 - f) / f) : "?";  // to total_ at the rate so far
    s = limit_ ? fmt::format("[{}] step {} (limit {})  elapsed {}  at most {} more", stage_, done, total_, hms(el), left)
               : fmt::format("[{}] {:5.1f}%  step {}/{}  elapsed {}  ETA {}", stage_, 100.0 * f, done, total_, hms(el),
                             left);
  } else {
    s = fmt::format("[{}] step {}  elapsed {}", stage_, done, hms(el));
  }
  if (!extra.empty()) s += "  " + extra;
  if (tty_) fmt::print(stderr, "\r{:<110}", s);
  else fmt::print(stderr, "{}\n", s);
  std::fflush(stderr);
}

void Progress::finish(const std::string& extra) {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  if (tty_) fmt::print(stderr, "\r{:<110}\r", "");
  fmt::print(stderr, "[{}] done in {}{}\n", stage_, hms(el), extra.empty() ? "" : "  " + extra);
}

}  // namespace crumble
