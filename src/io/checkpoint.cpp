#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <xxhash.h>

namespace crumble {

namespace {
constexpr char magic[8] = {'C', 'R', 'M', 'B', 'C', 'K', 'P', 'T'};
constexpr char magic_v1[8] = {'C', 'R', 'M', 'B', 'C', 'K', 'P', '1'};  // format 1: no header, no checksum
constexpr std::uint32_t byte_order_mark = 0x01020304u;

template <class T>
void put(std::vector<char>& b, T v) {
  const auto* p = reinterpret_cast<const char*>(&v);
  b.insert(b.end(), p, p + sizeof(T));
}
template <class T>
T get(const std::vector<char>& b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof(T));
  return v;
}

std::uint64_t checksum(const char* data, std::size_t n) { return XXH3_64bits(data, n); }

std::string reason(int err) { return std::strerror(err); }

[[noreturn]] void fail_io(const std::string& what, const std::string& file, int err) {
  throw std::runtime_error(fmt::format("{} '{}': {}", what, file, reason(err)));
}

// Writes all of data to fd; returns 0 or the errno of the failure.
int write_all(int fd, const std::vector<char>& data) {
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t w = ::write(fd, data.data() + off, data.size() - off);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) return errno;
    if (w == 0) return EIO;
    off += static_cast<std::size_t>(w);
  }
  return 0;
}

void sync_directory(const std::filesystem::path& file) {
  const auto dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);  // best effort: some file systems refuse fsync on directories
    ::close(fd);
  }
}
}  // namespace

std::vector<char> seal_checkpoint(const std::vector<char>& content) {
  std::vector<char> out(magic, magic + 8);
  out.reserve(checkpoint_header_size + content.size() + 8);
  put<std::uint32_t>(out, checkpoint_format_version);
  put<std::uint32_t>(out, byte_order_mark);
  put<std::uint64_t>(out, content.size());
  out.insert(out.end(), content.begin(), content.end());
  put<std::uint64_t>(out, checksum(out.data(), out.size()));
  return out;
}

std::vector<char> open_checkpoint(const std::vector<char>& f, const std::string& name, std::uint32_t* version_out) {
  auto bad = [&](const std::string& what) { return CheckpointError(fmt::format("{}: {}", name, what)); };
  if (f.empty()) throw bad("empty file, not a checkpoint");
  if (f.size() < 8 || std::memcmp(f.data(), magic, 8) != 0) {
    if (f.size() >= 8 && std::memcmp(f.data(), magic_v1, 8) == 0)
      throw bad(fmt::format("checkpoint format version 1 (written before checkpoints carried a checksum); this "
                            "crumble reads version {}: start the run again with --force",
                            checkpoint_format_version));
    if (f.size() < 8 && std::memcmp(f.data(), magic, f.size()) == 0)
      throw bad(fmt::format("truncated: {} bytes, the header alone needs {}", f.size(), checkpoint_header_size));
    throw bad("not a crumble checkpoint (foreign file: it does not start with \"CRMBCKPT\")");
  }
  if (f.size() < checkpoint_header_size + 8)
    throw bad(fmt::format("truncated: {} bytes, header and checksum alone need {}", f.size(), checkpoint_header_size + 8));
  const auto version = get<std::uint32_t>(f, 8);
  const auto bom = get<std::uint32_t>(f, 12);
  const auto len = get<std::uint64_t>(f, 16);
  const std::size_t body = f.size() - checkpoint_header_size - 8;
  const bool sum_ok = len == body && get<std::uint64_t>(f, f.size() - 8) == checksum(f.data(), f.size() - 8);
  if (version > checkpoint_format_version)
    throw bad(sum_ok ? fmt::format("written by a newer crumble (checkpoint format version {}; this build reads "
                                   "version {}): resume it with that crumble",
                                   version, checkpoint_format_version)
                     : fmt::format("header claims checkpoint format version {} (this build reads version {}) and "
                                   "the checksum does not match: damaged, or from a newer crumble",
                                   version, checkpoint_format_version));
  if (bom != byte_order_mark && sum_ok) throw bad("written on a machine of the other byte order (foreign file)");
  if (len != body)
    throw bad(fmt::format("truncated or damaged: the header announces {} bytes of content, the file holds {}", len, body));
  if (!sum_ok)
    throw bad(fmt::format("damaged: checksum mismatch (stored {:016x}, computed {:016x} over {} bytes)",
                          get<std::uint64_t>(f, f.size() - 8), checksum(f.data(), f.size() - 8), f.size() - 8));
  if (version < 2) throw bad(fmt::format("unsupported checkpoint format version {}", version));
  if (version_out) *version_out = version;
  return {f.begin() + static_cast<std::ptrdiff_t>(checkpoint_header_size), f.end() - 8};
}

std::vector<char> read_checkpoint(const std::string& path) { return open_checkpoint(read_file(path), path); }

void write_file_atomic(const std::string& path, const std::vector<char>& data, const std::string& keep_previous) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_io("cannot create", tmp, errno);
  int err = write_all(fd, data);
  if (err == 0 && ::fsync(fd) != 0 && errno != EINVAL) err = errno;
  if (::close(fd) != 0 && err == 0 && errno != EINTR) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    fail_io("cannot write", tmp, err);
  }
  if (!keep_previous.empty() && ::access(path.c_str(), F_OK) == 0) {
    // Hard link + rename: `path` exists at every moment.
    const std::string prev_tmp = keep_previous + ".tmp";
    ::unlink(prev_tmp.c_str());
    if (::link(path.c_str(), prev_tmp.c_str()) != 0 || ::rename(prev_tmp.c_str(), keep_previous.c_str()) != 0) {
      const int e = errno;
      ::unlink(prev_tmp.c_str());
      ::unlink(tmp.c_str());
      fail_io("cannot keep the previous checkpoint as", keep_previous, e);
    }
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    fail_io("cannot rename the new file to", path, e);
  }
  sync_directory(path);
}

std::vector<char> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(fmt::format("{}: cannot be read: {}", path, reason(errno)));
  std::vector<char> out{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw CheckpointError(fmt::format("{}: read error: {}", path, reason(errno)));
  return out;
}

}  // namespace crumble
