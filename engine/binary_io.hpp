// Little-endian binary streams for checkpoints: fixed-size scalars and length-prefixed arrays of
// trivially copyable values, written and read bit for bit.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/errors.hpp"

namespace cohesim {

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out) : out_(out) {}
  template <class T>
  void scalar(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void array(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    scalar<uint64_t>(v.size());
    out_.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
  }
  void string(const std::string& s) {
    scalar<uint64_t>(s.size());
    out_.write(s.data(), std::streamsize(s.size()));
  }

 private:
  std::ostream& out_;
};

// Reads at most `bytes` bytes: a length prefix asking for more than is left is refused before anything is
// allocated for it.
class BinaryReader {
 public:
  BinaryReader(std::istream& in, std::string what, uint64_t bytes = UINT64_MAX)
      : in_(in), what_(std::move(what)), left_(bytes) {}
  template <class T>
  T scalar() {
    T v{};
    take(sizeof v);
    in_.read(reinterpret_cast<char*>(&v), sizeof v);
    check();
    return v;
  }
  template <class T>
  void array(std::vector<T>& v, uint64_t max_size = uint64_t(1) << 34) {
    const auto n = scalar<uint64_t>();
    if (n > max_size || n > left_ / sizeof(T))
      throw InputError(what_ + ": corrupt (array of " + std::to_string(n) + " elements)");
    take(n * sizeof(T));
    v.resize(n);
    in_.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T)));
    check();
  }
  std::string string() {
    const auto n = scalar<uint64_t>();
    if (n > (1u << 24) || n > left_) throw InputError(what_ + ": corrupt (string of " + std::to_string(n) + " bytes)");
    take(n);
    std::string s(n, '\0');
    in_.read(s.data(), std::streamsize(n));
    check();
    return s;
  }

 private:
  void take(uint64_t n) {
    if (n > left_) throw InputError(what_ + ": truncated");
    left_ -= n;
  }
  void check() {
    if (!in_) throw InputError(what_ + ": truncated or unreadable");
  }
  std::istream& in_;
  std::string what_;
  uint64_t left_;
};

}  // namespace cohesim
