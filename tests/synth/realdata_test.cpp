#include <gtest/gtest.h>

#include "pls4d/kitti/files.hpp"
#include "pls4d/synth/generator.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::synth {
namespace {

TEST(SynthRealDataTest, DefaultCalibrationIsTheRealKittiOne) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const auto real = kitti::readCalib(root / "sequences" / "00" / "calib.txt");
  SynthOptions o = loadDefaultSynthOptions();
  o.frames = 1;
  o.sensor.azimuth_steps = 16;
  const auto ours = SequenceGenerator(o).calibration();
  EXPECT_TRUE(ours.velo_to_cam.isApprox(real.velo_to_cam, 1e-12));
  for (const auto& [name, p] : real.projections) EXPECT_TRUE(ours.projections.at(name).isApprox(p, 1e-12)) << name;
}

TEST(SynthRealDataTest, ScansLookLikeRealOnesInSizeAndHeight) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const auto real = kitti::readScan(root / "sequences" / "00" / "velodyne" / "000000.bin");
  SynthOptions o = loadDefaultSynthOptions();
  o.frames = 1;
  const auto ours = SequenceGenerator(o).frame(0).cloud;
  // Same order of size (real: about 120k) and the ground about 1.73 m below the sensor.
  EXPECT_NEAR(static_cast<double>(ours.size()), static_cast<double>(real.size()), 0.25 * real.size());
  auto median_z = [](const PointCloud& c) {
    std::vector<float> z;
    for (std::size_t i = 0; i < c.size(); ++i) z.push_back(c.xyz(i).z());
    std::nth_element(z.begin(), z.begin() + static_cast<long>(z.size() / 4), z.end());
    return z[z.size() / 4];
  };
  EXPECT_NEAR(median_z(ours), median_z(real), 0.3);
}

}  // namespace
}  // namespace pls4d::synth
