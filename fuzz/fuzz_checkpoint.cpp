// The checkpoint reader. The first byte chooses what the rest is: 0, a whole checkpoint
// file (so the envelope checks are fuzzed: almost everything stops at the checksum);
// otherwise, the content inside a valid envelope (so the state decoder is fuzzed past
// the checksum). Either way: an Experiment or a CheckpointError.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/log.hpp"
#include "protocol/experiment.hpp"

namespace {
const crumble::ParamSet& params() {
  static const crumble::ParamSet ps = crumble::parse_config(R"(
[sample]
nx = 10
ny = 10
[[stage]]
type = "compress"
[[stage]]
type = "relax"
[[stage]]
type = "fracture"
)",
                                                             "fuzz.toml", "/nonexistent");
  return ps;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::vector<char> rest(reinterpret_cast<const char*>(data) + 1, reinterpret_cast<const char*>(data) + size);
  const std::vector<char> file = data[0] == 0 ? rest : crumble::seal_checkpoint(rest);
  crumble::Log quiet;
  quiet.quiet = true;
  try {
    auto x = crumble::Experiment::decode(params(), "/nonexistent", file, "fuzz.bin", quiet);
    (void)x.finished();
  } catch (const crumble::CheckpointError&) {
  }
  return 0;
}
