#pragma once
// Byte streams of a tracker's state (TrackerInterface::saveState / restoreState): plain
// fixed-width values in the host's byte order, since a state file never leaves its machine.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "pls4d/core/error.hpp"

namespace pls4d::tracking::detail {

class StateWriter {
 public:
  template <typename T>
  void put(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    out_ += s;
  }
  template <typename T>
  void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

// Throws pls4d::Error (kFormat, "tracker state") on a truncated or inconsistent state.
class StateReader {
 public:
  explicit StateReader(const std::string& in) : in_(in) {}
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  template <typename T>
  std::vector<T> vector() {
    const auto n = get<std::uint64_t>();
    if (n > (in_.size() - pos_) / sizeof(T)) fail("truncated");
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), in_.data() + pos_, n * sizeof(T));  // an empty v's data() may be null
    pos_ += n * sizeof(T);
    return v;
  }
  void finish() const {
    if (pos_ != in_.size()) fail("bytes after the end");
  }
  [[noreturn]] static void fail(const std::string& what) { throw Error(ErrorCode::kFormat, "tracker state", what); }

 private:
  void need(std::uint64_t n) const {
    if (n > in_.size() - pos_) fail("truncated");
  }
  const std::string& in_;
  std::size_t pos_ = 0;
};

}  // namespace pls4d::tracking::detail
