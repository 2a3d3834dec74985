// The public output of a labelled scan: the PointCloud2 layout and colours, per-instance
// summaries and velocities, the points back in the sensor frame, and its options file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/alignment/transform_scan.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/interop/instance_summary.hpp"
#include "pls4d/interop/label_colors.hpp"
#include "pls4d/interop/labelled_points.hpp"
#include "pls4d/interop/public_output.hpp"
#include "pls4d/interop/public_output_options.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::interop {
namespace {

constexpr std::uint32_t kCar = 10, kRoad = 40;

std::uint32_t label(std::uint32_t raw, std::uint32_t instance) { return raw | (instance << 16); }

TEST(LabelledPointsTest, LayoutIsXyzIntensityLabelRgbIn24Bytes) {
  const LabelConfig config = LabelConfig::loadDefault();
  PointCloud scan;
  scan.push_back(1.0f, 2.0f, 3.0f, 0.5f);
  scan.push_back(-4.0f, 5.5f, -0.25f, 0.0f);
  const PointCloud2 cloud = makeLabelledPointCloud(scan, {label(kCar, 3), kRoad}, config, 2'500'000'001LL, "velodyne");
  EXPECT_EQ(cloud.header.stamp.sec, 2);
  EXPECT_EQ(cloud.header.stamp.nanosec, 500'000'001u);
  EXPECT_EQ(cloud.header.frame_id, "velodyne");
  EXPECT_EQ(cloud.height, 1u);
  EXPECT_EQ(cloud.width, 2u);
  EXPECT_EQ(cloud.point_step, 24u);
  EXPECT_EQ(cloud.row_step, 48u);
  EXPECT_EQ(cloud.data.size(), 48u);
  ASSERT_EQ(cloud.fields.size(), 6u);
  const char* names[] = {"x", "y", "z", "intensity", "label", "rgb"};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(cloud.fields[i].name, names[i]);
    EXPECT_EQ(cloud.fields[i].offset, 4 * i);
    EXPECT_EQ(cloud.fields[i].datatype, i == 4 ? PointField::kUint32 : PointField::kFloat32);
    EXPECT_EQ(cloud.fields[i].count, 1u);
  }
  const LabelledPoint p = labelledPointAt(cloud, 1);
  EXPECT_EQ(p.x, -4.0f);
  EXPECT_EQ(p.y, 5.5f);
  EXPECT_EQ(p.z, -0.25f);
  EXPECT_EQ(p.label, kRoad);
  const auto road_bgr = config.colorBgr(kRoad);
  EXPECT_EQ(p.rgb, (std::uint32_t{road_bgr[2]} << 16) | (std::uint32_t{road_bgr[1]} << 8) | road_bgr[0]);
  EXPECT_EQ(labelledPointAt(cloud, 0).rgb, instanceColorRgb(3));
  EXPECT_THROW(labelledPointAt(cloud, 2), Error);
  EXPECT_THROW(makeLabelledPointCloud(scan, {kRoad}, config, 0, "velodyne"), Error);
}

TEST(LabelColorsTest, InstancesGetDistinctStableColoursAndStuffItsClassColour) {
  const LabelConfig config = LabelConfig::loadDefault();
  EXPECT_EQ(labelColorRgb(label(kCar, 5), config), labelColorRgb(label(kCar, 5), config));
  EXPECT_EQ(labelColorRgb(label(kCar, 5), config), instanceColorRgb(5));
  for (std::uint32_t id = 1; id < 50; ++id) EXPECT_NE(instanceColorRgb(id), instanceColorRgb(id + 1)) << id;
  // A car without an instance keeps the car colour; road never takes an instance colour.
  const auto car = config.colorBgr(kCar);
  EXPECT_EQ(labelColorRgb(kCar, config), (std::uint32_t{car[2]} << 16) | (std::uint32_t{car[1]} << 8) | car[0]);
  EXPECT_EQ(labelColorRgb(label(kRoad, 9), config), labelColorRgb(kRoad, config));
  const float packed = packRgbAsFloat(0x00123456u);
  std::uint32_t bits;
  std::memcpy(&bits, &packed, 4);
  EXPECT_EQ(bits, 0x00123456u);
}

TEST(InstanceSummaryTest, CountsCentroidBoxAndMajorityClassPerInstance) {
  PointCloud scan;
  scan.push_back(0, 0, 0, 0);
  scan.push_back(2, 0, 0, 0);
  scan.push_back(2, 4, 1, 0);
  scan.push_back(9, 9, 9, 0);  // road, no instance
  scan.push_back(-1, -1, -1, 0);
  const auto out = summariseInstances(scan, {label(kCar, 7), label(kCar, 7), label(18, 7), kRoad, label(30, 2)});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].track_id, 2u);
  EXPECT_EQ(out[0].semantic_id, 30u);
  EXPECT_EQ(out[1].track_id, 7u);
  EXPECT_EQ(out[1].semantic_id, kCar);  // 2 car votes against 1 truck
  EXPECT_EQ(out[1].point_count, 3u);
  EXPECT_FLOAT_EQ(out[1].centroid[0], 4.0f / 3.0f);
  EXPECT_FLOAT_EQ(out[1].centroid[1], 4.0f / 3.0f);
  EXPECT_EQ(out[1].box_min, (std::array<float, 3>{0, 0, 0}));
  EXPECT_EQ(out[1].box_max, (std::array<float, 3>{2, 4, 1}));
  EXPECT_FALSE(out[1].has_velocity);
  EXPECT_THROW(summariseInstances(scan, {kRoad}), Error);
}

std::vector<Instance> oneInstanceAt(float x, float y) {
  Instance i;
  i.track_id = 4;
  i.centroid = {x, y, 0.0f};
  return {i};
}

TEST(InstanceVelocitiesTest, VelocityIsWorldMotionInTheCurrentSensorAxes) {
  InstanceVelocities v(2, 0.1);
  // The sensor drives +x at 10 m/s and is turned 90 degrees (its x axis = world y). A parked
  // car has velocity 0 whatever the ego motion; a car 5 m/s along world x shows -5 on sensor y.
  Pose p0 = Pose::Identity(), p1 = Pose::Identity();
  p0.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p1.linear() = p0.linear();
  p1.translation() = Eigen::Vector3d(1.0, 0, 0);  // 0.1 s later
  // World = R * local + t. Parked at world (0, 10): local (10, 0) at p0 and, at p1,
  // R^T ((0, 10) - (1, 0)) = (10, 1).
  auto parked0 = oneInstanceAt(10, 0), parked1 = oneInstanceAt(10, 1);
  v.update(parked0, "00", 0, p0);
  EXPECT_FALSE(parked0[0].has_velocity);
  v.update(parked1, "00", 1, p1);
  ASSERT_TRUE(parked1[0].has_velocity);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(parked1[0].velocity[k], 0.0f, 1e-4) << k;

  InstanceVelocities w(2, 0.1);
  // World (0, 10) -> (0.5, 10) in 0.1 s: local (10, 0) -> R^T ((0.5, 10) - (1, 0)) = (10, 0.5).
  auto moving0 = oneInstanceAt(10, 0), moving1 = oneInstanceAt(10, 0.5f);
  w.update(moving0, "00", 0, p0);
  w.update(moving1, "00", 1, p1);
  ASSERT_TRUE(moving1[0].has_velocity);
  EXPECT_NEAR(moving1[0].velocity[0], 0.0f, 1e-4);
  EXPECT_NEAR(moving1[0].velocity[1], -5.0f, 1e-4);
}

TEST(InstanceVelocitiesTest, ANewSequenceOrALongGapStartsWithoutVelocity) {
  InstanceVelocities v(2, 0.1);
  auto a = oneInstanceAt(1, 0), b = oneInstanceAt(2, 0), c = oneInstanceAt(3, 0);
  v.update(a, "00", 0, Pose::Identity());
  v.update(b, "01", 1, Pose::Identity());  // same id, other sequence
  EXPECT_FALSE(b[0].has_velocity);
  v.update(c, "01", 5, Pose::Identity());  // unseen for 4 frames > 2
  EXPECT_FALSE(c[0].has_velocity);
  auto d = oneInstanceAt(4, 0), e = oneInstanceAt(5, 0);
  v.update(d, "01", 6, Pose::Identity());
  EXPECT_TRUE(d[0].has_velocity);
  v.update(e, "01", 7, Pose::Identity());
  auto again = oneInstanceAt(1, 0);
  v.update(again, "01", 0, Pose::Identity());  // the sequence replayed from its start
  auto next = oneInstanceAt(9, 0);
  v.update(next, "01", 1, Pose::Identity());  // compared with frame 0 of this pass, not frame 7
  ASSERT_TRUE(next[0].has_velocity);
  EXPECT_NEAR(next[0].velocity[0], 80.0f, 1e-3);
}

TEST(PublicOutputOptionsTest, ShippedFileLoadsAndBadValuesNameTheirField) {
  const auto o = loadPublicOutputOptions(configPath("public_output.yaml"));
  EXPECT_TRUE(o.enabled);
  EXPECT_EQ(o.frame_id, "velodyne");
  pls4d::testing::TempDir dir("pls4d-public-options");
  const auto bad = [&](const std::string& body, const std::string& field) {
    const auto path = dir.path() / "p.yaml";
    std::ofstream(path) << "public_output:\n" << body;
    try {
      loadPublicOutputOptions(path.string());
      ADD_FAILURE() << "accepted: " << body;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const std::string tail = "  velocity_max_gap_frames: 2\n  scan_period_s: 0.1\n";
  const std::string ok = "  enabled: true\n  frame_id: velodyne\n  join_buffer_frames: 8\n" + tail;
  bad("  enabled: true\n  frame_id: ''\n  join_buffer_frames: 8\n" + tail, "frame_id");
  bad("  enabled: true\n  frame_id: v\n  join_buffer_frames: 0\n" + tail, "join_buffer_frames");
  bad("  enabled: maybe\n  frame_id: v\n  join_buffer_frames: 8\n" + tail, "enabled");
  bad(ok + "  colour: red\n", "colour");
  bad("  enabled: true\n  frame_id: v\n  join_buffer_frames: 8\n  scan_period_s: 0.1\n", "velocity_max_gap_frames");
  bad("  enabled: true\n  frame_id: v\n  join_buffer_frames: 8\n  velocity_max_gap_frames: 2\n  scan_period_s: 0\n",
      "scan_period_s");
  EXPECT_THROW(loadPublicOutputOptions((dir.path() / "missing.yaml").string()), Error);
}

// The public output's points are the .bin's exactly (no round trip through float32 world
// coordinates, which moved them up to 0.11 mm), with NaN where the aligner drops a point.
TEST(PublicOutputRealDataTest, SensorPointsAreTheBinsWithTheAlignersDroppedPointsMarked) {
  PLS4D_REQUIRE_REAL_DATA(root);
  const kitti::Dataset dataset(root.string());
  alignment::AlignmentOptions options;
  options.min_range = 3.0;  // the real scans' car-body returns lie within 3 m: some are dropped
  alignment::Aligner aligner(options);
  std::size_t dropped = 0;
  for (const auto& id : dataset.sequenceIds()) {
    const kitti::Sequence seq = dataset.sequence(id);
    const kitti::Frame frame = seq.frame(seq.size() - 1);  // the frame farthest from the sequence origin
    const alignment::AlignedScan aligned = aligner.align(frame.id, frame.cloud, frame.pose, frame.stamp);
    std::size_t invalid = 0;
    const PointCloud kept = alignment::keepValidityRange(frame.cloud, options, invalid);
    ASSERT_EQ(kept.size(), frame.cloud.size());
    EXPECT_EQ(invalid, aligned.invalid_points) << id;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      ASSERT_EQ(kept.remission(i), frame.cloud.remission(i));
      if (!aligned.valid(i)) {
        ASSERT_TRUE(std::isnan(kept.xyz(i).x())) << id << " point " << i;
        continue;
      }
      ASSERT_EQ(kept.xyz(i), frame.cloud.xyz(i)) << id << " point " << i;
    }
    dropped += invalid;
  }
  EXPECT_GT(dropped, 0u);  // the comparison covers dropped points too
}

}  // namespace
}  // namespace pls4d::interop
