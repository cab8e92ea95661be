// The sweep file reader: a plan or a ConfigError. The reader takes a path (it resolves
// the base config next to it), so each input is written to a private temporary
// directory that also holds a base config.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/parameters.hpp"
#include "protocol/sweep.hpp"

namespace {
const std::filesystem::path& dir() {
  static const std::filesystem::path d = [] {
    const auto p = std::filesystem::temp_directory_path() / ("crumble_fuzz_sweep_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    std::FILE* f = std::fopen((p / "base.toml").c_str(), "w");
    std::fputs("[sample]\nnx = 12\nny = 12\n[[stage]]\ntype = \"compress\"\n", f);
    std::fclose(f);
    return p;
  }();
  return d;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = dir() / "sweep.toml";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    const auto plan = crumble::load_sweep(path.string(), (dir() / "out").string());
    for (const auto& pt : plan.points) (void)crumble::run_arguments(plan, pt, "/bin/false");
  } catch (const crumble::ConfigError&) {
  }
  return 0;
}
