#pragma once
// Minimal binary (de)serialisation for checkpoints: raw little-endian values and
// length-prefixed vectors. Exact bits, so a resumed run continues bit for bit. The
// reader never reads past its buffer (lengths are checked without overflow) and
// refuses a bool that is neither 0 nor 1 or an enum outside its range, so any content
// is either loaded or refused with a std::runtime_error.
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
    static_assert(std::is_trivially_copyable_v<T> && !std::is_enum_v<T>, "enums: get_enum()");
    if constexpr (std::is_same_v<T, bool>) {
      return get_bool();
    } else {
    T v;
    need(sizeof(T));
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
    }
  }
  bool get_bool() {
    const auto b = get<std::uint8_t>();
    if (b > 1) throw std::runtime_error("inconsistent content: a flag is neither 0 nor 1");
    return b == 1;
  }
  // An enum whose values are 0..last.
  template <class E>
  E get_enum(E last) {
    using U = std::underlying_type_t<E>;
    const auto u = get<U>();
    if (u < 0 || u > static_cast<U>(last)) throw std::runtime_error("inconsistent content: an enum is out of range");
    return static_cast<E>(u);
  }
  template <class T>
  void get_vec(std::vector<T>& v) {
    static_assert(!std::is_same_v<T, bool> && !std::is_enum_v<T>);
    const auto n = get<std::uint64_t>();
    if (n > (buf_.size() - pos_) / sizeof(T)) fail();
    v.resize(n);
    if (n > 0) std::memcpy(static_cast<void*>(v.data()), buf_.data() + pos_, n * sizeof(T));  // data() may be null
    pos_ += n * sizeof(T);
  }
  std::string get_str() {
    const auto n = get<std::uint64_t>();
    if (n > buf_.size() - pos_) fail();
    std::string s(buf_.data() + pos_, n);
    pos_ += n;
    return s;
  }
  bool at_end() const { return pos_ == buf_.size(); }

 private:
  void need(std::size_t n) const {
    if (n > buf_.size() - pos_) fail();
  }
  [[noreturn]] static void fail() { throw std::runtime_error("inconsistent content: a length runs past the end"); }
  const std::vector<char>& buf_;
  std::size_t pos_ = 0;
};

}  // namespace crumble
