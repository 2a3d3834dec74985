#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "raw_file.hpp"

namespace pls4d::kitti {
namespace {

constexpr std::size_t kPointBytes = PointCloud::kStride * sizeof(float);

// A float is NaN or infinite exactly when all its exponent bits are set. Testing the bits
// (instead of std::isfinite per value) lets the compiler vectorise this pass over the whole
// scan, so the check costs a fraction of the read.
bool allFinite(const float* values, std::size_t n) {
  std::uint32_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, values + i, sizeof(bits));
    bad |= static_cast<std::uint32_t>((bits & 0x7f800000u) == 0x7f800000u);
  }
  return bad == 0;
}

bool pointFinite(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(p[3]);
}

void handleNonFinite(std::vector<float>& values, const std::string& where, const ScanReadOptions& options) {
  const std::size_t n = values.size() / PointCloud::kStride;
  std::size_t zeroed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    float* p = &values[i * PointCloud::kStride];
    if (pointFinite(p)) continue;
    if (options.non_finite == NonFinitePolicy::kReject) {
      throw Error(ErrorCode::kFormat, where,
                  "point " + std::to_string(i) + " of " + std::to_string(n) +
                      " has a non-finite value (x, y, z, remission = " + std::to_string(p[0]) + ", " +
                      std::to_string(p[1]) + ", " + std::to_string(p[2]) + ", " + std::to_string(p[3]) +
                      "); read with NonFinitePolicy::kZero to keep it as a zero point");
    }
    // Zeroing (instead of dropping) keeps point i aligned with label i of the .label file.
    std::fill(p, p + PointCloud::kStride, 0.0f);
    if (options.zeroed_points != nullptr) options.zeroed_points->push_back(static_cast<std::uint32_t>(i));
    ++zeroed;
  }
  spdlog::warn("{}: zeroed {} of {} points with non-finite values", where, zeroed, n);
}

}  // namespace

PointCloud readScan(const std::filesystem::path& file, const ScanReadOptions& options) {
  const std::string where = file.string();
  detail::ReadFile in(file);
  const std::size_t bytes = in.size();
  if (bytes == 0) {
    // SemanticKITTI has no empty scans: an empty file is a truncated copy, not a scan of nothing.
    throw Error(ErrorCode::kFormat, where, "empty scan file (0 bytes)");
  }
  if (bytes % kPointBytes != 0) {
    throw Error(ErrorCode::kFormat, where,
                "size of " + std::to_string(bytes) +
                    " bytes is not a multiple of 16 (float32 x, y, z, remission per point): truncated or not a scan");
  }
  std::vector<float> values(bytes / sizeof(float));
  in.readExactly(values.data(), bytes);
  if (options.zeroed_points != nullptr) options.zeroed_points->clear();
  if (!allFinite(values.data(), values.size())) handleNonFinite(values, where, options);
  return PointCloud(std::move(values));
}

void writeScan(const std::filesystem::path& file, const PointCloud& cloud) {
  if (cloud.empty()) {
    throw Error(ErrorCode::kInvalidArgument, file.string(), "refusing to write an empty scan (readScan rejects it)");
  }
  // Per-point time is not part of the KITTI format and is not written.
  detail::writeBytes(file, cloud.data(), cloud.size() * kPointBytes);
}

}  // namespace pls4d::kitti
