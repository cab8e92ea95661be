#pragma once
// Running commands from tests: exit code and the combined stdout + stderr.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace crumble::test {

struct Cmd {
  int code;
  std::string out;
};

inline Cmd shell(const std::string& cmd) {
  Cmd r{-1, {}};
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  while (f && fgets(buf.data(), buf.size(), f)) r.out += buf.data();
  const int st = f ? pclose(f) : -1;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// `crumble ARGS`.
inline Cmd crumble_cli(const std::string& args) { return shell(std::string(CRUMBLE_BINARY) + " " + args); }

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace crumble::test
