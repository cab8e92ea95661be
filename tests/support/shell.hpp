#pragma once
// Running commands from tests: exit code and the combined stdout + stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace crumble::test {

// `mpirun` with 2 local ranks, as the MPI tests start it. In the sanitizer build the
// ranks run without leak checking: Open MPI unloads its components in MPI_Finalize, so
// what they keep until exit cannot be named (or suppressed) when LeakSanitizer looks;
// address and undefined-behaviour checks stay on (docs/reliability.md).
inline std::vector<std::string> mpirun_args() {
  std::vector<std::string> a = {"mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2"};
#ifdef __SANITIZE_ADDRESS__
  a.insert(a.end(), {"-x", "ASAN_OPTIONS=detect_leaks=0:detect_stack_use_after_return=1"});
#endif
  return a;
}
inline std::string mpirun_command() {
  std::string c;
  for (const auto& w : mpirun_args()) c += w + " ";
  return c;
}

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

// A fresh, empty directory TMP/PREFIX_PID_NAME. Per process: ctest runs each test in
// its own process, in parallel, and tests that build the same fixture must not share it.
inline std::filesystem::path scratch_dir(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// DIR/case.toml: three short stages of 14 x 14 powders (about a second), with `extra`
// (TOML lines) added to the fracture stage; returns its path.
inline std::filesystem::path short_case(const std::filesystem::path& dir, const std::string& extra = "") {
  std::ofstream(dir / "case.toml") << R"(
[sample]
nx = 14
ny = 14
[[stage]]
type = "compress"
max_time = 0.002
[[stage]]
type = "relax"
cycles = 0.5
[[stage]]
type = "fracture"
max_strain = 0.1
)" << extra;
  return dir / "case.toml";
}

// short_case's run in DIR/run; returns the run directory. The run must succeed.
inline std::filesystem::path short_run(const std::filesystem::path& dir) {
  const auto cs = short_case(dir);
  const auto run = dir / "run";
  const auto r = crumble_cli("run " + cs.string() + " --out " + run.string());
  if (r.code != 0) throw std::runtime_error("short_run failed: " + r.out);
  return run;
}

// The number after "KEY": in a JSON text (summary.json); throws if the key is missing.
inline double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) throw std::runtime_error("no " + key);
  return std::stod(json.substr(at + key.size() + 4));
}

}  // namespace crumble::test
