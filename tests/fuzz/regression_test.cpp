// Inputs the fuzz targets found, as unit tests of the code they broke. Each one failed before
// its fix; seeds/<target>/regression-* replays the same bytes through the target.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "convert.hpp"  // libs/transport/src: fromIdl
#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/service/stage_messages.hpp"
#include "pls4d/volume/volume_options.hpp"

namespace pls4d::service {
namespace {

// `points` points at the window's last offset, in a window of as many frames as num_scans says,
// up to one more than a window has.
transport::Volume4D volumeMessage(std::size_t points, std::uint32_t num_scans) {
  transport::Volume4D m;
  m.num_scans = num_scans;
  const std::size_t frames = std::min<std::uint32_t>(num_scans, volume::kMaxTau + 1);
  m.scan_frames.assign(frames, 0);
  m.scan_points.assign(frames, 0);
  if (frames > 0) m.scan_points.back() = static_cast<std::uint32_t>(points);
  if (frames > 1) m.past_source_index.assign(points, 0);
  else m.current_scan_size = static_cast<std::uint32_t>(points);
  m.xyz.assign(points * 3, 0.f);
  return m;
}

// One point in a window of `scans` scans (the frames say how many), at the last offset.
transport::NetworkOutput outputMessage(std::size_t scans, std::size_t frames) {
  transport::NetworkOutput m;
  m.scan_frames.assign(frames, 0);
  m.scan_points.assign(scans, 0);
  if (scans > 0) m.scan_points.back() = 1;
  if (scans > 1) m.past_source_index = {0};
  else m.current_scan_size = 1;
  m.semantic_class = {1};
  m.objectness = {1.f};
  m.xyz = {1.f, 2.f, 3.f};
  return m;
}

// fuzz_msg_volume: num_scans sized two arrays, so one sample asked for gigabytes (libFuzzer:
// out-of-memory, malloc(9395240960)); a window has at most volume::kMaxTau scans.
TEST(FuzzRegressionTest, VolumeMessageWithMoreScansThanAWindowIsAnError) {
  EXPECT_THROW(toVolume(volumeMessage(0, std::numeric_limits<std::uint32_t>::max())), Error);
  EXPECT_THROW(toVolume(volumeMessage(1, volume::kMaxTau + 1)), Error);
  EXPECT_EQ(toVolume(volumeMessage(1, volume::kMaxTau)).frames.size(), static_cast<std::size_t>(volume::kMaxTau));
}

// fuzz_msg_network_output: t was cast to an integer unchecked (UBSan: -nan is outside the range
// of representable values of type 'unsigned int'), and a large t sized the window arrays. The
// message now carries no t: the window is scan_frames with a count of points per scan, and a
// window larger than a volume's, or counts that disagree with it, are errors.
TEST(FuzzRegressionTest, NetworkOutputWithAWindowLargerThanAnyVolumeIsAnError) {
  const auto tau = static_cast<std::size_t>(volume::kMaxTau);
  EXPECT_THROW(toVolume(outputMessage(tau + 1, tau + 1)), Error);
  EXPECT_THROW(toVolume(outputMessage(tau, tau - 1)), Error);
  EXPECT_THROW(toVolume(outputMessage(0, 0)), Error);  // a point in no scan
  const auto v = toVolume(outputMessage(tau, tau));
  EXPECT_EQ(v.frames.size(), tau);
  EXPECT_EQ(v.t, std::vector<float>{static_cast<float>(tau - 1)});
}

// fuzz_msg_network_output: an embedding_dim past INT_MAX (with no points, so every size check
// passed) became a negative model::NetworkOutput::embedding_dim.
TEST(FuzzRegressionTest, NetworkOutputWithAnEmbeddingDimPastIntIsAnError) {
  transport::NetworkOutput m;
  m.embedding_dim = 0x80000000u;
  EXPECT_THROW(toNetworkOutput(m), Error);
  m.embedding_dim = 32;
  EXPECT_EQ(toNetworkOutput(m).embedding_dim, 32);
}

// fuzz_msg_network_output: with no thing point the embedding and variance checks pass for any
// dim, and the dense rows (points x dim, as they were then) asked for 24 GB (ASan: out of memory). And a variance_dim
// other than embedding_dim + 4 passed too, so the tracker's clustering read past the variance.
TEST(FuzzRegressionTest, NetworkOutputDimsAreBoundedAndAgree) {
  transport::NetworkOutput m = outputMessage(1, 1);
  m.semantic_class = {9};  // road: not a thing, so no objectness, embedding or variance row comes
  m.objectness = {};
  m.embedding_dim = model::kMaxEmbeddingDim + 1;
  m.variance_dim = m.embedding_dim + 4;
  EXPECT_THROW(toNetworkOutput(m), Error);
  m.embedding_dim = 0x7fff0000u;
  m.variance_dim = m.embedding_dim + 4;
  EXPECT_THROW(toNetworkOutput(m), Error);
  m.embedding_dim = 8;
  m.variance_dim = 8;  // the clustering reads rows of embedding_dim + 4
  EXPECT_THROW(toNetworkOutput(m), Error);
  m.variance_dim = 12;
  const model::NetworkOutput out = toNetworkOutput(m);
  EXPECT_TRUE(out.embedding.empty());  // no thing, no row; the road point names none
  EXPECT_TRUE(out.variance.empty());
  EXPECT_EQ(out.row, std::vector<std::uint32_t>{model::NetworkOutput::kNoRow});
}

// fuzz_msg_service_status: a bounded string (IDL string<32> is char[33]) filled to the last byte
// with no terminator was read as 33 characters, past its bound.
TEST(FuzzRegressionTest, BoundedStringsWithoutATerminatorKeepTheirBound) {
  pls4d_msg_ServiceStatus s{};
  std::memset(s.service, 'a', sizeof s.service);
  std::memset(s.host, 'h', sizeof s.host);
  std::memset(s.state, 's', sizeof s.state);
  std::memset(s.last_error, 'e', sizeof s.last_error);
  std::memset(s.sensor_id, 'l', sizeof s.sensor_id);
  transport::ServiceStatus m;
  transport::detail::fromIdl(s, m, "pls4d/status");
  EXPECT_EQ(m.service, std::string(32, 'a'));
  EXPECT_EQ(m.host, std::string(64, 'h'));
  EXPECT_EQ(m.state, std::string(16, 's'));
  EXPECT_EQ(m.last_error, std::string(256, 'e'));
  EXPECT_EQ(m.header.sensor_id, std::string(64, 'l'));
}

// The same on the volume message, which carried a t per point too (schema 4): the window's
// point counts replace it, and counts that disagree with the points are errors.
TEST(FuzzRegressionTest, VolumeMessageWhosePointCountsDisagreeWithItsPointsIsAnError) {
  EXPECT_NO_THROW(toVolume(volumeMessage(3, 2)));
  for (std::uint32_t last : {0u, 2u, 4u, std::numeric_limits<std::uint32_t>::max()}) {
    auto m = volumeMessage(3, 2);
    m.scan_points.back() = last;
    EXPECT_THROW(toVolume(m), Error) << "count " << last;
  }
  auto m = volumeMessage(3, 2);
  m.scan_points.push_back(0);  // a count for a scan the window does not have
  EXPECT_THROW(toVolume(m), Error);
}

// fuzz_yaml_label_config: a null key ("? : outlier") or a complex one made the duplicate-key
// check's as<string>() throw yaml-cpp's TypedBadConversion past every caller (std::terminate).
TEST(FuzzRegressionTest, LabelConfigWithAKeyThatIsNotAnIdIsAnError) {
  for (const std::string key : {"?", "? [1, 2]", "[1, 2]", "{a: 1}"}) {
    const std::string yaml = "labels:\n  0: unlabeled\n  " + key + " : outlier\n";
    try {
      LabelConfig::parse(yaml, "labels.yaml");
      ADD_FAILURE() << key << ": accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("labels.yaml: labels"), std::string::npos) << e.what();
    }
  }
}

// fuzz_yaml_label_config: a split given as a map ("valid: {-256: }") was iterated as a list, and
// reading the invalid nodes that gives threw YAML::InvalidNode, which also escaped the handler
// meant to name the bad value (it asked the invalid node whether it was a scalar).
TEST(FuzzRegressionTest, LabelConfigWithASplitThatIsNotAListIsAnError) {
  std::ifstream in(configPath("semantic-kitti.yaml"));
  const std::string shipped((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NE(shipped.find("split:"), std::string::npos);
  EXPECT_NO_THROW(LabelConfig::parse(shipped, "labels.yaml"));
  for (const std::string split : {"split:\n  valid:\n    -256 :\n", "split:\n  valid: 8\n", "split:\n  [1]: [8]\n"}) {
    const std::string yaml = shipped.substr(0, shipped.find("split:")) + split;
    try {
      LabelConfig::parse(yaml, "labels.yaml");
      ADD_FAILURE() << split << ": accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("labels.yaml: split"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace pls4d::service
