#pragma once
#include <filesystem>
#include <string_view>

namespace pls4d {

// Writes `contents` to `path` (creating its folder) through a temporary file in the same folder
// that is renamed over `path` once complete: a reader, or a rerun after a crash or a full disk,
// sees the old file or the new one, never half of one. Throws pls4d::Error (kIo) naming the file
// and the reason.
void writeFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace pls4d
