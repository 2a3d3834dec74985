#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "raw_file.hpp"

namespace pls4d::kitti {

std::vector<std::uint32_t> readLabels(const std::filesystem::path& file, std::optional<std::size_t> expected_points) {
  const std::string where = file.string();
  detail::ReadFile in(file);
  const std::size_t bytes = in.size();
  if (bytes == 0) throw Error(ErrorCode::kFormat, where, "empty label file (0 bytes)");
  if (bytes % sizeof(std::uint32_t) != 0) {
    throw Error(ErrorCode::kFormat, where,
                "size of " + std::to_string(bytes) + " bytes is not a multiple of 4 (uint32 per point)");
  }
  const std::size_t count = bytes / sizeof(std::uint32_t);
  // Checked before reading: a mismatched file is rejected without paying for its contents.
  if (expected_points && *expected_points != count) {
    throw Error(ErrorCode::kMismatch, where,
                "has " + std::to_string(count) + " labels but the scan has " + std::to_string(*expected_points) +
                    " points");
  }
  std::vector<std::uint32_t> labels(count);
  in.readExactly(labels.data(), bytes);
  return labels;
}

void writeLabels(const std::filesystem::path& file, const std::vector<std::uint32_t>& labels) {
  if (labels.empty()) {
    throw Error(ErrorCode::kInvalidArgument, file.string(), "refusing to write an empty label file (readLabels rejects it)");
  }
  detail::writeBytes(file, labels.data(), labels.size() * sizeof(std::uint32_t));
}

}  // namespace pls4d::kitti
