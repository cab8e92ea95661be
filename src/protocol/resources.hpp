#pragma once
// What a run will need, known before anything is allocated: memory (from the engine's
// data structures) and a first time estimate (docs/reliability.md).
#include <cstdint>
#include <string>

#include "core/parameters.hpp"

namespace crumble {

struct RunEstimate {
  std::uint64_t powders = 0;
  double bytes = 0;         // peak resident memory expected [B]
  double step_seconds = 0;  // wall time of one step at `threads`
  int threads = 1;
  double dt = 0;                    // the step (grid cases; 0 if unknown before the file is read)
  std::int64_t compress_steps = 0;  // the compression's time limit in steps (0: none or unknown)
};

// The powders the case asks for: nx x ny, or the data lines of particles.file (counted,
// not read). Throws ConfigError if the file cannot be opened.
std::uint64_t planned_powders(const ParamSet& ps);

// Peak memory: per powder the particle arrays, the packed lines, the cell and pair
// indices; per pair (contact_pairs_per_powder of them, a dense 2D packing) the pair list
// with its history and the copy kept across rebuilds; the larger transient of a
// checkpoint (the content twice: the writer's buffer and the sealed copy) or a VTU
// snapshot; the initial contacts of the relaxation and fracture; the crack map; and
// the process itself (libraries, OpenMP, fonts).
RunEstimate estimate_run(const ParamSet& ps, int threads);

// Throws ConfigError (exit 2, before any allocation) when the estimate exceeds the
// memory available (io/system_memory.hpp), naming the sample, the estimate and that memory.
void check_memory(const ParamSet& ps, int threads);

// One log line: the estimate, and for large runs the time a step and the compression's
// limit take.
std::string describe_estimate(const RunEstimate& r);

// Half-list pairs per powder within a_i + a_j + skin in a compressed sample (a hexagonal
// crystal has 3; the paper's 200 x 200 runs at Delta = 3 end with about 3.1 contacts,
// the skin adds a few more).
inline constexpr double contact_pairs_per_powder = 3.5;
// The resident memory of the process before the sample, measured (crumble run of a
// 3 x 3 case on Debian 12: 9-10 MB).
inline constexpr double process_bytes = 10e6;
// Wall time per powder-step times threads, from the 200 x 200 paper runs on a 2-core
// Intel Xeon (family 6 model 167; docs/results/paper_200x200/delta3_seed2/log.txt: compression 16.7 ns,
// fracture 20.0 ns per powder-step at 2 threads).
inline constexpr double powder_step_thread_seconds = 40e-9;

}  // namespace crumble
