#pragma once
// One labelled scan as the public PointCloud2: fields x y z intensity (FLOAT32), label (UINT32,
// the .label encoding: raw SemanticKITTI id | instance << 16) and rgb (FLOAT32-packed 0x00RRGGBB,
// as PCL and rviz read it), 24 bytes per point, little-endian, in the scan's own sensor frame.
#include <cstdint>
#include <string>
#include <vector>

#include "pls4d/core/label_config.hpp"
#include "pls4d/core/point_cloud.hpp"
#include "pls4d/interop/point_cloud2.hpp"

namespace pls4d::interop {

inline constexpr std::uint32_t kLabelledPointStep = 24;

// The field layout above (x 0, y 4, z 8, intensity 12, label 16, rgb 20).
std::vector<PointField> labelledPointFields();

// scan: the raw scan (sensor frame); labels: one .label value per point. Throws pls4d::Error
// (kInvalidArgument) when the counts differ.
PointCloud2 makeLabelledPointCloud(const PointCloud& scan, const std::vector<std::uint32_t>& labels,
                                   const LabelConfig& config, std::int64_t stamp_ns, const std::string& frame_id);

// Reads point i of a cloud made by makeLabelledPointCloud (tests, the PCL client, exporters).
struct LabelledPoint {
  float x = 0, y = 0, z = 0, intensity = 0;
  std::uint32_t label = 0;
  std::uint32_t rgb = 0;  // 0x00RRGGBB
};
LabelledPoint labelledPointAt(const PointCloud2& cloud, std::size_t i);

}  // namespace pls4d::interop
