#include "pls4d/core/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include "pls4d/core/error.hpp"

namespace pls4d {

void writeFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  const auto folder = path.parent_path();
  if (!folder.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) throw Error(ErrorCode::kIo, path.string(), "cannot create its folder " + folder.string() + ": " + ec.message());
  }
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw Error(ErrorCode::kIo, path.string(), std::string("cannot write: ") + std::strerror(errno));
  const bool written = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;  // a full disk may only show here
  const int close_errno = errno;
  if (!written || !closed) {
    std::remove(tmp.c_str());
    throw Error(ErrorCode::kIo, path.string(),
                std::string("cannot write: ") + std::strerror(!written ? write_errno : close_errno));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(ErrorCode::kIo, path.string(), "cannot replace: " + ec.message());
  }
}

}  // namespace pls4d
