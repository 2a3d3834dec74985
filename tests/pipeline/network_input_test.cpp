#include <gtest/gtest.h>

#include "pls4d/pipeline/inference_backend.hpp"
#include "pls4d/volume/volume_builder.hpp"

namespace pls4d::pipeline {
namespace {

// What the in-process chain hands the network: each volume point's position, offset, height in
// the current sensor frame and remission, from the scans the volume was drawn from.
TEST(NetworkInputTest, CarriesEachVolumePointsRemissionFromItsScan) {
  volume::VolumeOptions o;
  o.strategy = volume::Strategy::kImportance;
  o.tau = 2;
  o.ratio = 1.0;
  std::vector<alignment::AlignedScan> scans(2);
  std::vector<volume::ScanPredictions> predictions(2);
  for (FrameIndex f = 0; f < 2; ++f) {
    scans[f].id = {"00", f};
    for (int i = 0; i < 40; ++i)
      scans[f].world_points.push_back(0.5f * static_cast<float>(i), 2.0f * static_cast<float>(f), 0.3f,
                                      0.01f * static_cast<float>(i + 50 * f));  // KITTI's 0.01 steps
    predictions[f].objectness.assign(40, 0.5f);
    predictions[f].learning_class.assign(40, 9);
  }
  std::vector<volume::WindowScan> window{{&scans[1], nullptr, nullptr}, {&scans[0], &predictions[0], nullptr}};
  const auto v = volume::VolumeBuilder(o).build(window);
  ASSERT_GT(v.size(), 40u);
  const auto in = networkInput(v);
  ASSERT_EQ(in.size(), v.size());
  ASSERT_EQ(in.remission.size(), v.size());
  for (std::size_t j = 0; j < v.size(); ++j) {
    const auto& s = scans[v.source_frame[j]];
    EXPECT_NEAR(in.remission[j], s.world_points.remission(v.source_index[j]), 0.5f / 255.0f + 1e-6f) << j;
    EXPECT_EQ(in.xyzt[4 * j + 3], v.t[j]);
    EXPECT_EQ(in.sensor_z[j], v.z_sensor[j]);
  }
}

}  // namespace
}  // namespace pls4d::pipeline
