// Recordings read back by other people's code: @mcap/core (stream and indexed readers),
// @foxglove/rosmsg (ros2msg schemas), @foxglove/rosmsg2-serialization (CDR) and the official
// ROS 2 Humble definitions of @foxglove/rosmsg-msgs-common, through tests/node/check_*.js.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pls4d/core/label_config.hpp"
#include "pls4d/interop/labelled_points.hpp"
#include "pls4d/interop/labelled_points_recorder.hpp"
#include "pls4d/interop/ros_cdr.hpp"
#include "pls4d/testing/node_tools.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::interop {
namespace {

using nlohmann::json;

const std::filesystem::path kNodeDir = std::filesystem::path(PLS4D_SOURCE_DIR) / "tests" / "node";

struct NodeResult {
  int exit_code = -1;
  std::string out, err;
};

NodeResult runNode(const std::string& node, const std::string& script, const std::filesystem::path& file,
                   const std::filesystem::path& scratch) {
  const auto err_file = scratch / "node.stderr";
  const std::string cmd = "'" + node + "' '" + (kNodeDir / script).string() + "' '" + file.string() +
                          "' --labels all 2>'" + err_file.string() + "'";
  NodeResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  std::stringstream ss;
  ss << err.rdbuf();
  r.err = ss.str();
  return r;
}

// The JavaScript readers run where scripts/setup installed them; a test without them skips, or
// fails with CI=true (pls4d/testing/node_tools.hpp).
#define PLS4D_REQUIRE_NODE_READERS(node) \
  PLS4D_REQUIRE_NODE_TOOLS();            \
  const std::string node = ::pls4d::testing::nodeExecutable()

json runChecker(const std::string& node, const std::string& script, const std::filesystem::path& file,
                const std::filesystem::path& scratch) {
  const NodeResult r = runNode(node, script, file, scratch);
  EXPECT_EQ(r.exit_code, 0) << script << " failed:\n" << r.err << r.out;
  if (r.exit_code != 0) return json();
  try {
    return json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << script << " printed no JSON (" << e.what() << "):\n" << r.out;
    return json();
  }
}

// A small scan with things (car, person: instance ids) and stuff (road, vegetation, unlabeled).
struct Scan {
  PointCloud points;
  std::vector<std::uint32_t> labels;
};
Scan makeScan(int n, std::uint32_t salt) {
  static const std::uint32_t kClasses[] = {10, 30, 40, 70, 0};
  Scan s;
  for (int i = 0; i < n; ++i) {
    s.points.push_back(0.1f * i, -0.2f * i, 0.05f * static_cast<float>(salt), 0.01f * i);
    const std::uint32_t raw = kClasses[(static_cast<std::uint32_t>(i) + salt) % 5];
    const std::uint32_t instance = raw == 10 || raw == 30 ? 1 + (static_cast<std::uint32_t>(i) % 3) + salt : 0;
    s.labels.push_back(raw | (instance << 16));
  }
  return s;
}

InstanceArray makeInstances(std::uint32_t frame, std::int64_t stamp_ns) {
  InstanceArray a;
  a.header.stamp = RosTime::fromNanoseconds(stamp_ns);
  a.header.frame_id = "velodyne";
  a.sequence_id = "08";
  a.frame = frame;
  for (std::uint32_t k = 0; k <= frame; ++k) {
    Instance i;
    i.track_id = 100 + k;
    i.semantic_id = k % 2 == 0 ? 10 : 30;
    i.point_count = 5 + k;
    i.centroid = {1.0f * k, 2.0f, -0.5f};
    i.box_min = {0.0f, 1.0f, -1.0f};
    i.box_max = {2.0f * k, 3.0f, 0.0f};
    i.has_velocity = k > 0;
    i.velocity = {0.5f, 0.0f, 0.0f};
    a.instances.push_back(i);
  }
  return a;
}

void expectLabelledFields(const json& msg) {
  const std::vector<std::string> names{"x", "y", "z", "intensity", "label", "rgb"};
  const std::vector<int> offsets{0, 4, 8, 12, 16, 20};
  const std::vector<int> datatypes{7, 7, 7, 7, 6, 7};
  ASSERT_EQ(msg.at("fields").size(), names.size()) << msg.at("fields").dump();
  for (std::size_t f = 0; f < names.size(); ++f) {
    const json& field = msg.at("fields").at(f);
    EXPECT_EQ(field.at("name"), names[f]);
    EXPECT_EQ(field.at("offset"), offsets[f]);
    EXPECT_EQ(field.at("datatype"), datatypes[f]);
    EXPECT_EQ(field.at("count"), 1);
  }
  EXPECT_EQ(msg.at("point_step"), 24);
  EXPECT_EQ(msg.at("height"), 1);
  EXPECT_EQ(msg.at("is_bigendian"), false);
}

constexpr std::int64_t kT0 = 1'700'000'000'000'000'000;  // ns
constexpr std::int64_t kPeriod = 100'000'000;            // 10 Hz

TEST(RecordingNodeTest, ThreeScansReadBackWithFoxgloveAndMcapReaders) {
  PLS4D_REQUIRE_NODE_READERS(node);
  testing::TempDir dir;
  const auto path = dir.path() / "run.mcap";
  const LabelConfig config = LabelConfig::loadDefault();
  std::vector<Scan> scans;
  {
    LabelledPointsRecorder recorder(path);
    for (std::uint32_t f = 0; f < 3; ++f) {
      scans.push_back(makeScan(40 + 7 * static_cast<int>(f), f));
      const std::int64_t t = kT0 + f * kPeriod;
      recorder.record(makeLabelledPointCloud(scans.back().points, scans.back().labels, config, t, "velodyne"),
                      makeInstances(f, t), t);
    }
    EXPECT_EQ(recorder.recordedScans(), 3u);
    recorder.close();
  }
  const json s = runChecker(node, "check_mcap.js", path, dir.path());
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s.at("profile"), "ros2");
  EXPECT_EQ(s.at("library"), "pls4d");
  EXPECT_EQ(s.at("message_count"), 6);
  EXPECT_EQ(s.at("indexed_message_count"), 6);
  EXPECT_EQ(s.at("statistics_message_count"), 6);
  EXPECT_EQ(s.at("chunk_indexes"), 1);
  EXPECT_EQ(s.at("data_section_crc_ok"), true);
  EXPECT_NE(s.at("summary_crc"), 0);

  const json& points = s.at("topics").at(kLabelledPointsTopic);
  EXPECT_EQ(points.at("schema"), "sensor_msgs/msg/PointCloud2");
  EXPECT_EQ(points.at("schema_encoding"), "ros2msg");
  EXPECT_EQ(points.at("message_encoding"), "cdr");
  EXPECT_EQ(points.at("schema_matches_ros2humble"), true) << points.value("schema_mismatches", json()).dump(1);
  EXPECT_EQ(points.at("official_decode_equal"), true);
  EXPECT_LT(points.at("trailing_bytes"), 3 * 4) << "more than the padding after a message";
  EXPECT_EQ(points.at("sizes_multiple_of_4"), true);
  EXPECT_EQ(points.at("reencoded_equal"), true) << "Foxglove's CDR writer gives other bytes";
  EXPECT_EQ(points.at("count"), 3);
  EXPECT_EQ(points.at("statistics_count"), 3);
  EXPECT_NE(points.at("metadata").at("offered_qos_profiles").get<std::string>().find("reliability"), std::string::npos);
  ASSERT_EQ(points.at("messages").size(), 3u);
  for (std::size_t f = 0; f < 3; ++f) {
    SCOPED_TRACE(f);
    const json& m = points.at("messages").at(f);
    const std::int64_t t = kT0 + static_cast<std::int64_t>(f) * kPeriod;
    expectLabelledFields(m);
    EXPECT_EQ(m.at("width"), scans[f].labels.size());
    EXPECT_EQ(m.at("row_step"), 24 * scans[f].labels.size());
    EXPECT_EQ(m.at("data_bytes"), 24 * scans[f].labels.size());
    EXPECT_EQ(m.at("labels").get<std::vector<std::uint32_t>>(), scans[f].labels);
    EXPECT_EQ(m.at("frame_id"), "velodyne");
    EXPECT_EQ(m.at("stamp").at("sec"), t / 1'000'000'000);
    EXPECT_EQ(m.at("stamp").at("nanosec"), t % 1'000'000'000);
    EXPECT_EQ(m.at("log_time"), std::to_string(t));
    EXPECT_EQ(m.at("publish_time"), std::to_string(t));
    EXPECT_EQ(m.at("sequence"), f);
  }

  const json& inst = s.at("topics").at(kInstancesTopic);
  EXPECT_EQ(inst.at("schema"), "pls4d_msgs/msg/InstanceArray");
  EXPECT_EQ(inst.at("count"), 3);
  EXPECT_LT(inst.at("trailing_bytes"), 3 * 4);
  EXPECT_EQ(inst.at("sizes_multiple_of_4"), true);
  EXPECT_EQ(inst.at("reencoded_equal"), true) << "Foxglove's CDR writer gives other bytes";
  ASSERT_EQ(inst.at("messages").size(), 3u);
  for (std::uint32_t f = 0; f < 3; ++f) {
    SCOPED_TRACE(f);
    const json& m = inst.at("messages").at(f);
    const InstanceArray expected = makeInstances(f, kT0 + f * kPeriod);
    EXPECT_EQ(m.at("frame"), f);
    EXPECT_EQ(m.at("sequence_id"), "08");
    EXPECT_EQ(m.at("count"), expected.instances.size());
    std::vector<std::uint32_t> ids, semantic;
    std::vector<bool> has_velocity;
    for (const Instance& i : expected.instances) {
      ids.push_back(i.track_id);
      semantic.push_back(i.semantic_id);
      has_velocity.push_back(i.has_velocity);
    }
    EXPECT_EQ(m.at("ids").get<std::vector<std::uint32_t>>(), ids);
    EXPECT_EQ(m.at("semantic_ids").get<std::vector<std::uint32_t>>(), semantic);
    EXPECT_EQ(m.at("has_velocity").get<std::vector<bool>>(), has_velocity);
    EXPECT_EQ(
        m.at("centroids").back().get<std::vector<float>>(),
        (std::vector<float>(expected.instances.back().centroid.begin(), expected.instances.back().centroid.end())));
  }
}

TEST(RecordingNodeTest, ManyChunksAreIndexed) {
  PLS4D_REQUIRE_NODE_READERS(node);
  testing::TempDir dir;
  const auto path = dir.path() / "chunks.mcap";
  const LabelConfig config = LabelConfig::loadDefault();
  McapWriter::Options options;
  options.chunk_size = 1;  // every message closes its chunk
  {
    LabelledPointsRecorder recorder(path, options);
    for (std::uint32_t f = 0; f < 4; ++f) {
      const Scan scan = makeScan(10, f);
      const std::int64_t t = kT0 + f * kPeriod;
      recorder.record(makeLabelledPointCloud(scan.points, scan.labels, config, t, "velodyne"), makeInstances(f, t), t);
    }
    recorder.close();
  }
  const json s = runChecker(node, "check_mcap.js", path, dir.path());
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s.at("chunk_indexes"), 8);
  EXPECT_EQ(s.at("indexed_message_count"), 8);
  EXPECT_EQ(s.at("data_section_crc_ok"), true);
  EXPECT_EQ(s.at("topics").at(kLabelledPointsTopic).at("count"), 4);
  EXPECT_EQ(s.at("topics").at(kInstancesTopic).at("count"), 4);
}

TEST(RecordingNodeTest, AnEmptyRecordingIsValid) {
  PLS4D_REQUIRE_NODE_READERS(node);
  testing::TempDir dir;
  const auto path = dir.path() / "empty.mcap";
  LabelledPointsRecorder(path).close();
  const json s = runChecker(node, "check_mcap.js", path, dir.path());
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s.at("message_count"), 0);
  EXPECT_EQ(s.at("topics").at(kLabelledPointsTopic).at("count"), 0);
  EXPECT_EQ(s.at("topics").at(kLabelledPointsTopic).at("schema_matches_ros2humble"), true);
}

TEST(RecordingNodeTest, TheCheckerRejectsATruncatedRecording) {
  PLS4D_REQUIRE_NODE_READERS(node);
  testing::TempDir dir;
  const auto path = dir.path() / "run.mcap";
  const LabelConfig config = LabelConfig::loadDefault();
  {
    LabelledPointsRecorder recorder(path);
    const Scan scan = makeScan(20, 0);
    recorder.record(makeLabelledPointCloud(scan.points, scan.labels, config, kT0, "velodyne"), makeInstances(0, kT0),
                    kT0);
    recorder.close();
  }
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 20);  // footer and closing magic cut off
  const NodeResult r = runNode(node, "check_mcap.js", path, dir.path());
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_FALSE(r.err.empty());
}

TEST(RecordingNodeTest, CdrBytesDecodeWithTheOfficialPointCloud2) {
  PLS4D_REQUIRE_NODE_READERS(node);
  testing::TempDir dir;
  const auto path = dir.path() / "cloud.cdr";
  const Scan scan = makeScan(33, 2);
  const PointCloud2 cloud =
      makeLabelledPointCloud(scan.points, scan.labels, LabelConfig::loadDefault(), kT0 + 5, "lidar_top");
  const std::vector<std::uint8_t> bytes = encodeCdr(cloud);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  const json s = runChecker(node, "check_cdr.js", path, dir.path());
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s.at("encapsulation"), json::array({0, 1, 0, 0}));
  EXPECT_EQ(s.at("bytes"), bytes.size());
  EXPECT_LT(s.at("trailing_bytes"), 4) << "only the padding follows the message";
  EXPECT_EQ(bytes.size() % 4, 0u);
  EXPECT_EQ(s.at("reencoded_equal"), true) << "Foxglove's CDR writer gives other bytes";
  expectLabelledFields(s);
  EXPECT_EQ(s.at("width"), 33);
  EXPECT_EQ(s.at("frame_id"), "lidar_top");
  EXPECT_EQ(s.at("stamp").at("nanosec"), (kT0 + 5) % 1'000'000'000);
  EXPECT_EQ(s.at("is_dense"), true);
  EXPECT_EQ(s.at("labels").get<std::vector<std::uint32_t>>(), scan.labels);
}

}  // namespace
}  // namespace pls4d::interop
