#pragma once
// The memory this process may still use: the least of the system's MemAvailable
// (/proc/meminfo) and the cgroup's limit less its use (/sys/fs/cgroup/memory.max,
// memory.current). CRUMBLE_MEMORY_AVAILABLE (bytes, or with K, M, G: 500M) replaces
// both, for tests and for a user who wants to keep memory for other work.
#include <optional>
#include <string>

namespace crumble {

struct AvailableMemory {
  double bytes = 0;
  std::string source;  // e.g. "MemAvailable of /proc/meminfo"
};

// nullopt when none of the sources can be read.
std::optional<AvailableMemory> available_memory();

// "1.5 GB", "230.0 MB", "12.0 kB" (powers of 1000).
std::string format_bytes(double bytes);

}  // namespace crumble
