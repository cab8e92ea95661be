#pragma once
// Checkpoint files (docs/reliability.md): a 24-byte header (magic "CRMBCKPT", format
// version, byte-order mark, content length), the content (the engine's exact state and
// the experiment's), and an XXH3-64 checksum over everything before it. A damaged,
// truncated, foreign or newer-version file is refused with a CheckpointError naming
// the file and what is wrong. Files are written to a temporary name, flushed and
// renamed, so a crash while writing never leaves a broken file as the latest, and a
// failed write leaves no temporary behind.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace crumble {

// 3: the fracture's peak and fractured strains in the experiment state (2 still read).
// 4: the fracture's saturation counts and strain, stage rebuild counts (2 and 3 still read).
// 5: the compression's mode (piston, affine, isotropic) and horizontal rate (2-4 still read).
// 6: the formed network and the damage before the fracture; the compression's settle phase (2-5 still read).
// 7: the settle ramp's time, fixed at its start (2-6 still read).
inline constexpr std::uint32_t checkpoint_format_version = 7;
inline constexpr std::size_t checkpoint_header_size = 24;

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Header + content + checksum.
std::vector<char> seal_checkpoint(const std::vector<char>& content);
// Verifies a whole checkpoint file's bytes and returns its content; `name` is used in
// messages; `version`, if given, receives the file's format version. Throws CheckpointError.
std::vector<char> open_checkpoint(const std::vector<char>& file, const std::string& name,
                                  std::uint32_t* version = nullptr);
// read_file + open_checkpoint.
std::vector<char> read_checkpoint(const std::string& path);

// Writes path atomically (temporary file, fsync, rename, fsync of the directory). With
// keep_previous non-empty, an existing file at path is first kept under that name (the
// previous checkpoint). Throws std::runtime_error naming the file and the system's
// reason (e.g. "No space left on device"); the temporary file is removed on failure.
void write_file_atomic(const std::string& path, const std::vector<char>& data, const std::string& keep_previous = "");
std::vector<char> read_file(const std::string& path);

}  // namespace crumble
