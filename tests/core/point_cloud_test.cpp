#include "pls4d/core/point_cloud.hpp"

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/core/pose.hpp"

namespace pls4d {

TEST(PointCloudTest, StoresInterleavedXyzr) {
  PointCloud cloud;
  cloud.push_back(1, 2, 3, 0.5f);
  cloud.push_back(4, 5, 6, 0.25f);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.raw(), (std::vector<float>{1, 2, 3, 0.5f, 4, 5, 6, 0.25f}));
  EXPECT_FLOAT_EQ(cloud.xyz(1).y(), 5.0f);
  EXPECT_FLOAT_EQ(cloud.remission(0), 0.5f);
  EXPECT_FLOAT_EQ(cloud.matrix()(1, 2), 6.0f);
  cloud.xyz(0).x() = 9;
  EXPECT_FLOAT_EQ(cloud.data()[0], 9.0f);
}

TEST(PointCloudTest, RejectsBufferNotMultipleOfFour) {
  EXPECT_THROW(PointCloud(std::vector<float>(7)), Error);
}

TEST(LabelEncodingTest, SplitsSemanticAndInstance) {
  const std::uint32_t l = encodeLabel(252, 17);
  EXPECT_EQ(l, (17u << 16) | 252u);
  EXPECT_EQ(semanticOf(l), 252u);
  EXPECT_EQ(instanceOf(l), 17u);
}

TEST(PoseTest, RowMajorRoundTrip) {
  const std::array<double, 12> m{1, 0, 0, 1.5, 0, 0, -1, 2.5, 0, 1, 0, -3};
  const Pose p = poseFromRowMajor3x4(m);
  EXPECT_EQ(poseToRowMajor3x4(p), m);
  EXPECT_NEAR((p * Eigen::Vector3d(0, 1, 0)).z(), -2.0, 1e-12);
}

}  // namespace pls4d
