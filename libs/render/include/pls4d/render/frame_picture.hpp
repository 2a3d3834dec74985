#pragma once
// The picture of one frame: a bird's-eye view of the prediction, titled "prediction", and, when
// ground truth is given, the ground truth's view beside it (titled "ground truth", so the
// picture is twice as wide), over a legend of the classes present.
#include <cstdint>
#include <string>
#include <vector>

#include "pls4d/render/bev.hpp"

namespace pls4d::render {

struct FramePictureOptions {
  BevOptions bev;
  std::string caption;  // a line above the views ("sequence 08, frame 000123"); empty: none
  bool legend = true;
  int text_scale = 3;  // titles, caption and legend
};

// Throws pls4d::Error (kMismatch) when a label array does not have one value per point.
Image renderFramePicture(const PointCloud& cloud, const std::vector<std::uint32_t>& prediction,
                         const std::vector<std::uint32_t>* ground_truth, const LabelConfig& config,
                         const FramePictureOptions& options = {});

}  // namespace pls4d::render
