#pragma once
// The project version (CRUMBLE_VERSION, from CMakeLists.txt) and the git commit the
// binary was built from ("unknown" outside git; "-dirty" with uncommitted changes).
#include <string>

namespace crumble {
const char* build_commit();  // generated at build time: cmake/write_version.cmake
inline std::string version_text() { return std::string(CRUMBLE_VERSION) + " (commit " + build_commit() + ")"; }
}  // namespace crumble
