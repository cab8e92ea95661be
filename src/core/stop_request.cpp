#include "core/stop_request.hpp"

#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <atomic>
#include <csignal>

namespace crumble {

namespace {
volatile std::sig_atomic_t g_signal = 0;
// Time of the first signal [ns, CLOCK_MONOTONIC]; written and read by the handler only
// (both signals are blocked while it runs) and by request_stop.
volatile long long g_first_ns = 0;
constexpr int max_children = 256;
std::atomic<pid_t> g_children[max_children];
static_assert(std::atomic<pid_t>::is_always_lock_free, "the signal handler reads the child table");

long long now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe
  return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

void handler(int sig) {
  if (g_signal == 0) {
    g_first_ns = now_ns();
    g_signal = sig;
    return;
  }
  if (static_cast<double>(now_ns() - g_first_ns) < stop_repeat_window * 1e9) return;  // the same request again
  // Second request: stop now. The children go with us.
  for (auto& c : g_children) {
    const pid_t pid = c.load();
    if (pid > 0) ::kill(pid, sig);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);  // delivered when the handler returns: the process ends by the signal
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa{};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGTERM);
  sigaddset(&sa.sa_mask, SIGINT);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  // A parent (the sweep) may start us with them blocked; a signal pending since then is
  // handled now.
  sigset_t both;
  sigemptyset(&both);
  sigaddset(&both, SIGTERM);
  sigaddset(&both, SIGINT);
  pthread_sigmask(SIG_UNBLOCK, &both, nullptr);
}

int stop_requested() { return g_signal; }

void request_stop(int sig) {
  if (g_signal == 0) {
    g_first_ns = now_ns();
    g_signal = sig;
  }
}

void clear_stop() {
  g_signal = 0;
  g_first_ns = 0;
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

void register_child(pid_t pid) {
  for (auto& c : g_children) {
    pid_t empty = 0;
    if (c.compare_exchange_strong(empty, pid)) return;
  }
}

void unregister_child(pid_t pid) {
  for (auto& c : g_children) {
    pid_t mine = pid;
    if (c.compare_exchange_strong(mine, 0)) return;
  }
}

}  // namespace crumble
