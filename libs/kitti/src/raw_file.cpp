#include "raw_file.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

#include <sys/stat.h>

#include "pls4d/core/atomic_file.hpp"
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
  // Through a temporary file and a rename: a full disk or a crash leaves the old file or none,
  // never a truncated one that a reader would take for a prediction.
  writeFileAtomically(file, std::string_view(static_cast<const char*>(data), bytes));
}

}  // namespace pls4d::kitti::detail
