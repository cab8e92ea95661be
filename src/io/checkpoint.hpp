#pragma once
// Checkpoint files: a magic header, then the engine's exact state and the experiment's.
// Written to a temporary file, flushed to disk and renamed, so a crash while writing
// never leaves a broken checkpoint as the latest.
#include <string>
#include <vector>

namespace crumble {

void write_file_atomic(const std::string& path, const std::vector<char>& data);
std::vector<char> read_file(const std::string& path);

}  // namespace crumble
