#include "pls4d/core/point_cloud.hpp"

#include "pls4d/core/error.hpp"

namespace pls4d {

PointCloud::PointCloud(std::vector<float> xyzr) : xyzr_(std::move(xyzr)) {
  if (xyzr_.size() % kStride != 0) {
    throw Error(ErrorCode::kInvalidArgument, "PointCloud",
                "interleaved buffer of " + std::to_string(xyzr_.size()) + " floats is not a multiple of 4");
  }
}

void PointCloud::resize(std::size_t n) {
  xyzr_.resize(n * kStride, 0.0f);
  if (!time_.empty()) time_.resize(n, 0.0f);
}

void PointCloud::clear() {
  xyzr_.clear();
  time_.clear();
}

void PointCloud::push_back(float x, float y, float z, float remission) {
  xyzr_.push_back(x);
  xyzr_.push_back(y);
  xyzr_.push_back(z);
  xyzr_.push_back(remission);
}

}  // namespace pls4d
