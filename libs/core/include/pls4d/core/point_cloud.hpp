#pragma once
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace pls4d {

// One LiDAR scan: float32 x, y, z, remission interleaved (the KITTI .bin layout), so that
// reading a file, filling a DDS sequence<float> or wrapping it in a torch tensor is one copy
// or none. Per-point time (seconds within the sweep, or scan offset in a 4D volume) is optional.
class PointCloud {
 public:
  static constexpr std::size_t kStride = 4;
  using Matrix = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;

  PointCloud() = default;
  explicit PointCloud(std::size_t n) : xyzr_(n * kStride, 0.0f) {}
  // Takes ownership of interleaved x, y, z, r values (size must be a multiple of 4).
  explicit PointCloud(std::vector<float> xyzr);

  std::size_t size() const { return xyzr_.size() / kStride; }
  bool empty() const { return xyzr_.empty(); }
  void reserve(std::size_t n) { xyzr_.reserve(n * kStride); }
  void resize(std::size_t n);
  void clear();
  void push_back(float x, float y, float z, float remission);

  float* data() { return xyzr_.data(); }
  const float* data() const { return xyzr_.data(); }
  const std::vector<float>& raw() const { return xyzr_; }

  Eigen::Map<Eigen::Vector3f> xyz(std::size_t i) { return Eigen::Map<Eigen::Vector3f>(&xyzr_[i * kStride]); }
  Eigen::Map<const Eigen::Vector3f> xyz(std::size_t i) const {
    return Eigen::Map<const Eigen::Vector3f>(&xyzr_[i * kStride]);
  }
  float& remission(std::size_t i) { return xyzr_[i * kStride + 3]; }
  float remission(std::size_t i) const { return xyzr_[i * kStride + 3]; }

  // N x 4 row-major view (x, y, z, r).
  Eigen::Map<Matrix> matrix() { return Eigen::Map<Matrix>(xyzr_.data(), static_cast<Eigen::Index>(size()), 4); }
  Eigen::Map<const Matrix> matrix() const {
    return Eigen::Map<const Matrix>(xyzr_.data(), static_cast<Eigen::Index>(size()), 4);
  }

  bool hasTime() const { return !time_.empty(); }
  std::vector<float>& time() { return time_; }
  const std::vector<float>& time() const { return time_; }

  bool operator==(const PointCloud& other) const { return xyzr_ == other.xyzr_ && time_ == other.time_; }

 private:
  std::vector<float> xyzr_;
  std::vector<float> time_;
};

}  // namespace pls4d
