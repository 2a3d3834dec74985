#pragma once
// What every fuzz target shares: the libFuzzer entry point's signature, the rule that
// pls4d::Error is a normal outcome (the project's documented answer to bad input) while
// anything else escapes and is a finding, one reused temporary file per process for the
// loaders that take a path, and a reader that turns fuzz bytes into field values.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace pls4d::fuzz {

// Loaders log warnings about the odd inputs they accept; at a million inputs that is noise
// and most of the time spent.
inline const bool kQuietLogs = [] {
  spdlog::set_level(spdlog::level::off);
  return true;
}();

// An invariant that a converted or loaded value must hold; a violation is a finding.
[[noreturn]] inline void checkFailed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", file, line, what);
  std::abort();
}
#define PLS4D_FUZZ_CHECK(cond) ((cond) ? (void)0 : ::pls4d::fuzz::checkFailed(#cond, __FILE__, __LINE__))

// Runs f; a pls4d::Error is the expected answer to bad input. Any other exception propagates
// (libFuzzer and the smoke driver both report it with the input).
template <typename F>
void expectOnlyPls4dErrors(F&& f) {
  try {
    f();
  } catch (const pls4d::Error&) {
  }
}

// A folder of this process's own under the temporary directory, removed at exit.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("pls4d-fuzz-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void writeFile(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// The one file a path-taking loader reads, rewritten for every input (creating a file per
// input would make the file system the bottleneck).
class InputFile {
 public:
  InputFile(const std::string& target, const std::string& file_name) : dir_(target), file_(dir_.path() / file_name) {}
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    writeFile(file_, data, size);
    return file_;
  }
  const std::filesystem::path& dir() const { return dir_.path(); }

 private:
  ScratchDir dir_;
  std::string file_;
};

// Consumes fuzz bytes as field values; past the end every value reads as zero, so short
// inputs still build a whole message.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t remaining() const { return size_ - pos_; }

  template <typename T>
  T take() {
    T v{};
    const std::size_t n = std::min(sizeof(T), remaining());
    if (n > 0) std::memcpy(&v, data_ + pos_, n);
    pos_ += n;
    return v;
  }
  std::uint8_t u8() { return take<std::uint8_t>(); }
  std::uint32_t u32() { return take<std::uint32_t>(); }
  bool flag() { return (u8() & 1u) != 0; }

  // count values of T, raw bytes (NaN and infinity included for floats).
  template <typename T>
  std::vector<T> values(std::size_t count) {
    std::vector<T> v(count);
    for (auto& x : v) x = take<T>();
    return v;
  }

  // A length near `consistent`: usually equal, sometimes off by a little, empty or a small
  // unrelated number, so that the converters' size checks meet every kind of disagreement.
  std::size_t lengthNear(std::size_t consistent) {
    const std::uint8_t mode = u8();
    switch (mode % 8) {
      case 5: return consistent + 1 + mode / 8 % 4;
      case 6: return consistent > 0 ? consistent - 1 - std::min<std::size_t>(consistent - 1, mode / 8 % 4) : 0;
      case 7: return mode & 0x80 ? 0 : mode / 8 % 16;
      default: return consistent;
    }
  }

  // A fixed-size char field filled from the input, NUL-terminated or (odd first byte) not.
  template <std::size_t N>
  void chars(char (&out)[N]) {
    const std::uint8_t len = u8();
    std::memset(out, 0, N);
    const std::size_t n = std::min<std::size_t>(len % (N + 1), N);
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<char>(u8());
  }

  // A NUL-terminated string of up to 32 bytes.
  std::string text() {
    const std::size_t n = u8() % 33;
    std::string s;
    for (std::size_t i = 0; i < n && remaining() > 0; ++i) s.push_back(static_cast<char>(u8()));
    return s.substr(0, s.find('\0'));
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace pls4d::fuzz
