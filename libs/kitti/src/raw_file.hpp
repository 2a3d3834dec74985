#pragma once
// Whole-file reads and writes with one fread/fwrite, each failure a pls4d::Error naming the file.
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>

namespace pls4d::kitti::detail {

// An open regular file for reading. Throws kIo when it is missing, not a regular file or
// cannot be opened.
class ReadFile {
 public:
  explicit ReadFile(const std::filesystem::path& file);
  ~ReadFile();
  ReadFile(const ReadFile&) = delete;
  ReadFile& operator=(const ReadFile&) = delete;

  std::size_t size() const { return size_; }
  // Reads exactly `bytes` bytes; a short read is kIo.
  void readExactly(void* dst, std::size_t bytes);

 private:
  std::string name_;
  std::FILE* file_ = nullptr;
  std::size_t size_ = 0;
};

// The whole file as text (kIo as ReadFile).
std::string readText(const std::filesystem::path& file);

// Writes `bytes` bytes, creating missing parent folders; any failure is kIo naming the file.
void writeBytes(const std::filesystem::path& file, const void* data, std::size_t bytes);

}  // namespace pls4d::kitti::detail
