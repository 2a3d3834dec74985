#include "pls4d/service/stage_messages.hpp"

#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"

namespace pls4d::service {
namespace {

// A seeded volume of three scans (offsets 0, 1, 2) of frames 7, 6, 5.
volume::Volume randomVolume(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-30.f, 30.f);
  volume::Volume v;
  v.sequence = "04";
  v.frames = {7, 6, 5};
  v.scan_begin = {0};
  for (int o = 0; o < 3; ++o) {
    const int n = 50 + 10 * o;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) v.xyz.push_back(u(rng));
      v.t.push_back(static_cast<float>(o));
      v.z_sensor.push_back(u(rng));
      v.source_frame.push_back(7 - o);
      v.source_index.push_back(static_cast<std::uint32_t>(i * 3));
    }
    v.scan_begin.push_back(v.t.size());
  }
  return v;
}

transport::Header header() {
  transport::Header h;
  h.sensor_id = "lidar";
  h.sequence = "04";
  h.frame = 7;
  return h;
}

TEST(StageMessagesTest, VolumeSurvivesTheVolumeMessageExactly) {
  const auto v = randomVolume(1);
  const auto back = toVolume(toVolumeMessage(v, header()));
  EXPECT_EQ(back.sequence, v.sequence);
  EXPECT_EQ(back.xyz, v.xyz);
  EXPECT_EQ(back.t, v.t);
  EXPECT_EQ(back.z_sensor, v.z_sensor);
  EXPECT_EQ(back.source_frame, v.source_frame);
  EXPECT_EQ(back.source_index, v.source_index);
  EXPECT_EQ(back.frames, v.frames);
  EXPECT_EQ(back.scan_begin, v.scan_begin);
  EXPECT_EQ(back.currentSize(), v.currentSize());
}

TEST(StageMessagesTest, NetworkOutputCarriesTheVolumeGeometryAndEveryOutput) {
  const auto v = randomVolume(2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  model::NetworkOutput out;
  out.embedding_dim = 3;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.semantic.push_back(static_cast<std::uint8_t>(1 + i % 19));
    out.semantic_probability.push_back(u(rng));
    out.objectness.push_back(u(rng));
    for (int k = 0; k < 3; ++k) out.embedding.push_back(u(rng));
    for (int k = 0; k < 7; ++k) out.variance.push_back(u(rng));
  }
  const auto msg = toOutputMessage(v, out, header());
  EXPECT_EQ(msg.variance_dim, 7u);
  // Embedding and variance rows travel for the thing points (classes 1..8) only, which the
  // clustering reads; the receiver gets them back in place and 0 elsewhere.
  std::size_t things = 0;
  for (const auto c : out.semantic) things += c >= 1 && c <= 8;
  ASSERT_GT(things, 0u);
  ASSERT_LT(things, v.size());
  EXPECT_EQ(msg.embedding.size(), things * 3);
  EXPECT_EQ(msg.variance.size(), things * 7);
  const auto back = toNetworkOutput(msg);
  EXPECT_EQ(back.semantic, out.semantic);
  EXPECT_EQ(back.semantic_probability, out.semantic_probability);
  EXPECT_EQ(back.objectness, out.objectness);
  ASSERT_EQ(back.embedding.size(), out.embedding.size());
  ASSERT_EQ(back.variance.size(), out.variance.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool thing = out.semantic[i] >= 1 && out.semantic[i] <= 8;
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_EQ(back.embedding[i * 3 + k], thing ? out.embedding[i * 3 + k] : 0.f) << i;
    for (std::size_t k = 0; k < 7; ++k)
      EXPECT_EQ(back.variance[i * 7 + k], thing ? out.variance[i * 7 + k] : 0.f) << i;
  }
  const auto geometry = toVolume(msg);
  EXPECT_EQ(geometry.xyz, v.xyz);
  EXPECT_EQ(geometry.frames, v.frames);
  EXPECT_EQ(geometry.currentSize(), v.currentSize());
}

TEST(StageMessagesTest, LabelledScanGivesBackTheRawLabelsAndTheFeedback) {
  const LabelConfig labels = LabelConfig::loadDefault();
  pipeline::TrackOutput out;
  std::mt19937 rng(4);
  for (int i = 0; i < 200; ++i) {
    const int c = static_cast<int>(rng() % 20);
    const std::uint32_t inst = labels.isThing(c) ? rng() % 5 : 0;
    out.scan.labels.push_back(encodeLabel(labels.toRaw(c), inst));
    out.scan.objectness.push_back(static_cast<float>(rng() % 100) / 100.f);
    out.scan.confidence.push_back(1.f);
    out.feedback.learning_class.push_back(static_cast<std::uint8_t>(c));
    out.feedback.objectness.push_back(out.scan.objectness.back());
  }
  const auto msg = toLabelledMessage(out, header());
  EXPECT_EQ(toRawLabels(msg, labels), out.scan.labels);
  const auto fb = toPredictions(msg);
  EXPECT_EQ(fb.learning_class, out.feedback.learning_class);
  EXPECT_EQ(fb.objectness, out.feedback.objectness);
}

// The current scan's raw size (invalid points included) crosses both volume messages, and the
// count of invalid points the labelled scan; a size below the current points is refused.
TEST(StageMessagesTest, TheCurrentScanSizeAndInvalidCountSurviveTheMessages) {
  auto v = randomVolume(5);
  v.current_scan_size = 200;  // 150 of its points were invalid
  EXPECT_EQ(toVolume(toVolumeMessage(v, header())).currentScanSize(), 200u);
  model::NetworkOutput out;
  out.embedding_dim = 1;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.semantic.push_back(1);
    out.semantic_probability.push_back(1.f);
    out.objectness.push_back(0.5f);
    out.embedding.push_back(0.f);
    out.variance.push_back(1.f);
  }
  EXPECT_EQ(toVolume(toOutputMessage(v, out, header())).currentScanSize(), 200u);
  auto bad = toVolumeMessage(v, header());
  bad.current_scan_size = 10;  // fewer than the 50 current points
  try {
    toVolume(bad);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_EQ(e.where(), "Volume4D.current_scan_size");
  }
  pipeline::TrackOutput labelled;
  labelled.scan.labels.assign(4, 0);
  labelled.scan.objectness.assign(4, 0.f);
  labelled.scan.confidence.assign(4, 0.f);
  labelled.feedback.learning_class.assign(4, 0);
  labelled.feedback.objectness.assign(4, 0.f);
  labelled.scan.invalid_points = 3;
  EXPECT_EQ(toLabelledMessage(labelled, header()).invalid_points, 3u);
}

TEST(StageMessagesTest, RejectsVolumeMessagesWithMismatchedArrays) {
  auto msg = toVolumeMessage(randomVolume(5), header());
  msg.source_index.pop_back();
  EXPECT_THROW(toVolume(msg), Error);
  msg = toVolumeMessage(randomVolume(5), header());
  msg.feature_dim = 2;
  EXPECT_THROW(toVolume(msg), Error);
  msg = toVolumeMessage(randomVolume(5), header());
  msg.num_scans = 2;  // points at offset 2 beyond the window
  EXPECT_THROW(toVolume(msg), Error);
}

TEST(StageMessagesTest, RejectsOutputAndLabelMessagesWithMismatchedArrays) {
  const auto v = randomVolume(6);
  model::NetworkOutput out;
  out.semantic.assign(v.size(), 1);
  out.semantic_probability.assign(v.size(), 1.f);
  out.objectness.assign(v.size(), 0.5f);
  auto msg = toOutputMessage(v, out, header());
  msg.class_probability.pop_back();
  EXPECT_THROW(toNetworkOutput(msg), Error);
  out.objectness.pop_back();
  EXPECT_THROW(toOutputMessage(v, out, header()), Error);
  // Embedding rows for every point where only the thing points' may come: refused, named.
  out.objectness.push_back(0.5f);
  out.semantic[0] = 9;  // road: no row
  out.embedding_dim = 2;
  out.embedding.assign(v.size() * 2, 0.1f);
  auto dense = toOutputMessage(v, out, header());
  ASSERT_EQ(dense.embedding.size(), (v.size() - 1) * 2);
  dense.embedding.assign(v.size() * 2, 0.1f);
  try {
    toNetworkOutput(dense);
    ADD_FAILURE() << "a row for every point accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("NetworkOutput.embedding"), std::string::npos) << e.what();
  }
  transport::LabelledScan scan;
  scan.semantic_class = {1, 2};
  scan.instance_id = {0};
  scan.objectness = {0.f, 0.f};
  EXPECT_THROW(toRawLabels(scan, LabelConfig::loadDefault()), Error);
  scan.objectness = {0.f};
  EXPECT_THROW(toPredictions(scan), Error);
}

TEST(StageMessagesTest, AlignedScanMessageRestoresThePoseInTheOrigin) {
  transport::AlignedScan msg;
  msg.header = header();
  msg.cloud = PointCloud(3);
  msg.sensor_z = {1.f, 2.f, 3.f};
  msg.pose.translation() = Eigen::Vector3d(1000.5, -20.25, 3.0);
  msg.origin = Eigen::Vector3d(990.0, -10.0, 1.0);
  const auto s = toAlignedScan(msg);
  EXPECT_EQ(s.sensorPosition(), Eigen::Vector3d(10.5, -10.25, 2.0));
  EXPECT_EQ(s.id.frame, 7u);
  msg.sensor_z.pop_back();
  EXPECT_THROW(toAlignedScan(msg), Error);
}

// A skipped scan goes down the chain marked: an empty volume, an empty network output, and a
// labelled scan of every raw point at label 0 that the sampler does not take as predictions.
TEST(StageMessagesTest, ASkippedScanStaysMarkedAndKeepsItsSizeDownTheChain) {
  transport::Header h;
  h.sequence = "07";
  h.frame = 5;
  const auto v = skippedVolumeMessage(h, 7);
  EXPECT_TRUE(v.skipped);
  EXPECT_EQ(v.num_scans, 0u);
  EXPECT_TRUE(v.xyzt.empty());
  EXPECT_EQ(v.current_scan_size, 7u);
  const auto o = skippedOutputMessage(v);
  EXPECT_TRUE(o.skipped);
  EXPECT_TRUE(o.xyzt.empty());
  EXPECT_EQ(o.header.frame, 5u);
  EXPECT_EQ(o.current_scan_size, 7u);
  const auto l = skippedLabelledMessage(o);
  EXPECT_TRUE(l.skipped);
  EXPECT_EQ(l.header.frame, 5u);
  EXPECT_EQ(l.semantic_class, std::vector<std::uint8_t>(7, 0));
  EXPECT_EQ(l.instance_id, std::vector<std::uint32_t>(7, 0));
  EXPECT_EQ(toRawLabels(l, LabelConfig::loadDefault()), std::vector<std::uint32_t>(7, 0));
}

}  // namespace
}  // namespace pls4d::service
