#pragma once
// Minimal binary (de)serialisation for checkpoints: raw little-endian values and
// length-prefixed vectors. Exact bits, so a resumed run continues bit for bit.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace crumble {

class BinaryWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* b = reinterpret_cast<const char*>(&v);
    buf.insert(buf.end(), b, b + sizeof(T));
  }
  template <class T>
  void put_vec(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    const auto* b = reinterpret_cast<const char*>(v.data());
    buf.insert(buf.end(), b, b + v.size() * sizeof(T));
  }
  void put_str(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf.insert(buf.end(), s.begin(), s.end());
  }
  std::vector<char> buf;
};

class BinaryReader {
 public:
  explicit BinaryReader(const std::vector<char>& b) : buf_(b) {}
  template <class T>
  T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  void get_vec(std::vector<T>& v) {
    const auto n = get<std::uint64_t>();
    need(n * sizeof(T));
    v.resize(n);
    std::memcpy(static_cast<void*>(v.data()), buf_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::string get_str() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s(buf_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  bool at_end() const { return pos_ == buf_.size(); }

 private:
  void need(std::size_t n) const {
    if (pos_ + n > buf_.size()) throw std::runtime_error("checkpoint is truncated or corrupt");
  }
  const std::vector<char>& buf_;
  std::size_t pos_ = 0;
};

}  // namespace crumble
