#include "pls4d/interop/labelled_points.hpp"

#include <cstring>

#include "pls4d/core/error.hpp"
#include "pls4d/interop/label_colors.hpp"

namespace pls4d::interop {
namespace {

template <typename T>
void put(std::uint8_t* dst, T value) {
  std::memcpy(dst, &value, sizeof value);  // x86 and ARM hosts are little-endian, as the cloud says
}

template <typename T>
T get(const std::uint8_t* src) {
  T value;
  std::memcpy(&value, src, sizeof value);
  return value;
}

}  // namespace

RosTime RosTime::fromNanoseconds(std::int64_t ns) {
  RosTime t;
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t rem = ns % 1'000'000'000;
  if (rem < 0) rem += 1'000'000'000, --sec;
  t.sec = static_cast<std::int32_t>(sec);
  t.nanosec = static_cast<std::uint32_t>(rem);
  return t;
}

std::vector<PointField> labelledPointFields() {
  return {{"x", 0, PointField::kFloat32, 1},         {"y", 4, PointField::kFloat32, 1},
          {"z", 8, PointField::kFloat32, 1},         {"intensity", 12, PointField::kFloat32, 1},
          {"label", 16, PointField::kUint32, 1},     {"rgb", 20, PointField::kFloat32, 1}};
}

PointCloud2 makeLabelledPointCloud(const PointCloud& scan, const std::vector<std::uint32_t>& labels,
                                   const LabelConfig& config, std::int64_t stamp_ns, const std::string& frame_id) {
  if (labels.size() != scan.size())
    throw Error(ErrorCode::kInvalidArgument, "labelled points",
                std::to_string(labels.size()) + " labels for a scan of " + std::to_string(scan.size()) + " points");
  PointCloud2 cloud;
  cloud.header.stamp = RosTime::fromNanoseconds(stamp_ns);
  cloud.header.frame_id = frame_id;
  cloud.width = static_cast<std::uint32_t>(scan.size());
  cloud.fields = labelledPointFields();
  cloud.point_step = kLabelledPointStep;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.data.resize(static_cast<std::size_t>(cloud.row_step));
  const float* xyzr = scan.data();
  std::uint8_t* out = cloud.data.data();
  for (std::size_t i = 0; i < scan.size(); ++i, xyzr += 4, out += kLabelledPointStep) {
    std::memcpy(out, xyzr, 4 * sizeof(float));  // x, y, z, intensity: the .bin layout
    put<std::uint32_t>(out + 16, labels[i]);
    put<std::uint32_t>(out + 20, labelColorRgb(labels[i], config));
  }
  return cloud;
}

LabelledPoint labelledPointAt(const PointCloud2& cloud, std::size_t i) {
  if (cloud.point_step != kLabelledPointStep || (i + 1) * kLabelledPointStep > cloud.data.size())
    throw Error(ErrorCode::kInvalidArgument, "labelled points",
                "point " + std::to_string(i) + " is outside a cloud of " + std::to_string(cloud.width) +
                    " points with point_step " + std::to_string(cloud.point_step));
  const std::uint8_t* p = cloud.data.data() + i * kLabelledPointStep;
  return {get<float>(p), get<float>(p + 4), get<float>(p + 8), get<float>(p + 12), get<std::uint32_t>(p + 16),
          get<std::uint32_t>(p + 20)};
}

}  // namespace pls4d::interop
