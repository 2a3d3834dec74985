#pragma once
// Colours of labelled points, shared by the PointCloud2 topic, PCD/PLY export and the pictures:
// stuff (and things without an instance) take the dev kit's color_map colour of their raw class;
// each thing instance takes its own colour, the same for its id in every scan and every output.
#include <cstdint>

#include "pls4d/core/label_config.hpp"

namespace pls4d::interop {

// 0x00RRGGBB for a .label value (raw id | instance << 16).
std::uint32_t labelColorRgb(std::uint32_t label, const LabelConfig& config);
// 0x00RRGGBB of an instance id (> 0): a fixed, well-spread hue per id, bright enough on black.
std::uint32_t instanceColorRgb(std::uint32_t instance_id);
// The packed-float form PCL's PointXYZRGB and rviz read: the bits of 0x00RRGGBB as a float.
float packRgbAsFloat(std::uint32_t rgb);

}  // namespace pls4d::interop
