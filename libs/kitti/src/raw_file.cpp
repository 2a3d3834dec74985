#include "raw_file.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

#include <sys/stat.h>

#include "pls4d/core/error.hpp"

namespace pls4d::kitti::detail {
namespace {

std::string errnoText() { return std::strerror(errno); }

}  // namespace

ReadFile::ReadFile(const std::filesystem::path& file) : name_(file.string()) {
  file_ = std::fopen(name_.c_str(), "rb");
  if (file_ == nullptr) throw Error(ErrorCode::kIo, name_, "cannot open for reading: " + errnoText());
  struct stat st {};
  if (::fstat(::fileno(file_), &st) != 0) {
    const std::string why = errnoText();
    std::fclose(file_);
    throw Error(ErrorCode::kIo, name_, "cannot stat: " + why);
  }
  if (!S_ISREG(st.st_mode)) {
    std::fclose(file_);
    throw Error(ErrorCode::kIo, name_, "not a regular file");
  }
  size_ = static_cast<std::size_t>(st.st_size);
}

ReadFile::~ReadFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void ReadFile::readExactly(void* dst, std::size_t bytes) {
  if (bytes == 0) return;
  const std::size_t got = std::fread(dst, 1, bytes, file_);
  if (got != bytes) {
    throw Error(ErrorCode::kIo, name_,
                "short read: " + std::to_string(got) + " of " + std::to_string(bytes) + " bytes" +
                    (std::ferror(file_) ? " (" + errnoText() + ")" : std::string()));
  }
}

std::string readText(const std::filesystem::path& file) {
  ReadFile in(file);
  std::string text(in.size(), '\0');
  in.readExactly(text.data(), text.size());
  return text;
}

void writeBytes(const std::filesystem::path& file, const void* data, std::size_t bytes) {
  const std::string name = file.string();
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    if (ec) throw Error(ErrorCode::kIo, name, "cannot create parent folder: " + ec.message());
  }
  std::FILE* out = std::fopen(name.c_str(), "wb");
  if (out == nullptr) throw Error(ErrorCode::kIo, name, "cannot open for writing: " + errnoText());
  const std::size_t put = bytes == 0 ? 0 : std::fwrite(data, 1, bytes, out);
  const bool write_failed = put != bytes;
  const std::string why = write_failed ? errnoText() : std::string();
  // fclose flushes: its failure (disk full) is a failed write too.
  if (std::fclose(out) != 0 && !write_failed) throw Error(ErrorCode::kIo, name, "cannot close: " + errnoText());
  if (write_failed) throw Error(ErrorCode::kIo, name, "short write: " + why);
}

}  // namespace pls4d::kitti::detail
