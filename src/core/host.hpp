// The CPU a figure was taken on (issue: speed measured on the host at hand): the
// model name, vendor, family and model as /proc/cpuinfo gives them on x86 Linux.
#pragma once

#include <string>

namespace crumble {

struct HostCpu {
  std::string name;    // "model name", e.g. "AMD EPYC 9B45"; "unknown" if none
  std::string vendor;  // "vendor_id", e.g. "GenuineIntel"
  int family = -1;     // "cpu family" (6: Intel Core/Xeon, 25: Zen 3/4, 26: Zen 5)
  int model = -1;      // "model"
  int cores = 0;       // processors listed
  // "Intel(R) Xeon(R) Processor @ 2.00GHz (family 6 model 85)"
  std::string label() const;
};

// The first processor's entries of a /proc/cpuinfo text (tests feed their own).
HostCpu parse_cpuinfo(const std::string& text);
// This machine's, read once.
const HostCpu& host_cpu();

}  // namespace crumble
