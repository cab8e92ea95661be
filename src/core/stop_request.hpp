#pragma once
// A clean stop on SIGTERM and SIGINT (docs/reliability.md). The handlers only record
// the signal; the run loop asks stop_requested() once per step, writes a checkpoint and
// returns 128 + signal. A second signal at least repeat_window after the first stops
// at once (default action: the process ends by that signal); one arriving sooner is
// the same request delivered twice (a batch scheduler signals every process of a job,
// and the sweep passes the signal on to its runs as well) and is ignored.
#include <sys/types.h>

namespace crumble {

inline constexpr double stop_repeat_window = 0.5;  // [s]

// Installs the handlers for SIGTERM and SIGINT (idempotent) and unblocks both.
void install_stop_handlers();
// The signal that asked for a stop, or 0.
int stop_requested();
// What the handler does on a first signal (for tests and for code that stops itself).
void request_stop(int sig);
// Forgets a request (tests).
void clear_stop();
// "SIGTERM", "SIGINT", or "signal N".
const char* signal_name(int sig);

// Child processes (the sweep's runs) that a second, immediate stop also ends: each is
// sent the signal before this process ends. Up to 256 at a time.
void register_child(pid_t pid);
void unregister_child(pid_t pid);

}  // namespace crumble
