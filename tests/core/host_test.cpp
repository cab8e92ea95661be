// The host's CPU as figures name it: parsed from /proc/cpuinfo text.
#include "core/host.hpp"

#include <gtest/gtest.h>

using namespace crumble;

TEST(HostCpu, ParsesTheFirstProcessorAndCountsAll) {
  const char* text =
      "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 26\nmodel\t\t: 2\n"
      "model name\t: AMD EPYC 9B45\nflags\t\t: fpu avx512f\n\n"
      "processor\t: 1\nvendor_id\t: AuthenticAMD\ncpu family\t: 26\nmodel\t\t: 2\n"
      "model name\t: AMD EPYC 9B45\n\n";
  const HostCpu c = parse_cpuinfo(text);
  EXPECT_EQ(c.name, "AMD EPYC 9B45");
  EXPECT_EQ(c.vendor, "AuthenticAMD");
  EXPECT_EQ(c.family, 26);
  EXPECT_EQ(c.model, 2);
  EXPECT_EQ(c.cores, 2);
  EXPECT_EQ(c.label(), "AMD EPYC 9B45 (family 26 model 2)");
}

TEST(HostCpu, OtherArchitecturesAndEmptyTextStayUnknown) {
  // An arm64 cpuinfo has no model name or family: the label says so, nothing throws.
  const HostCpu a = parse_cpuinfo("processor\t: 0\nBogoMIPS\t: 50.00\nCPU part\t: 0xd0c\n");
  EXPECT_EQ(a.name, "unknown");
  EXPECT_EQ(a.family, -1);
  EXPECT_EQ(a.cores, 1);
  EXPECT_EQ(a.label(), "unknown");
  const HostCpu e = parse_cpuinfo("");
  EXPECT_EQ(e.cores, 0);
  EXPECT_EQ(parse_cpuinfo("processor : 0\ncpu family : x\n").family, -1);
}

TEST(HostCpu, ThisMachineHasOne) {
  EXPECT_GT(host_cpu().cores, 0);
  EXPECT_FALSE(host_cpu().name.empty());
}
