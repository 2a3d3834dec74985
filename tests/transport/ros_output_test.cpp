// The public, ROS 2-shaped topics: PointCloud2 and InstanceArray round-trip through the
// transport in the default partition, and the bytes Cyclone puts on the wire are exactly the
// ROS 2 CDR that interop::encodeCdr writes (which tests/interop checks with Foxglove's decoder
// against ROS's own message definitions), so a ROS 2 node reads them with no bridge.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <cstdio>
#include <fstream>

#include "dds_fixture.hpp"
#include "labelled_points.h"
#include "pls4d/interop/labelled_points.hpp"
#include "pls4d/interop/ros_cdr.hpp"
#include "pls4d/testing/node_tools.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "pls4d/transport/topic.hpp"

namespace pls4d::transport::testing {
namespace {

PointCloud2 sampleCloud(std::mt19937& rng, std::size_t points) {
  PointCloud scan(seededFloats(rng, points * 4));
  std::vector<std::uint32_t> labels(points);
  for (std::size_t i = 0; i < points; ++i) labels[i] = i % 3 == 0 ? (10u | (7u << 16)) : 40u;
  return interop::makeLabelledPointCloud(scan, labels, LabelConfig::loadDefault(), 1'234'567'890'123LL, "velodyne");
}

InstanceArray sampleInstances() {
  InstanceArray a;
  a.header.stamp = {12, 345};
  a.header.frame_id = "velodyne";
  a.sequence_id = "08";
  a.frame = 5;
  interop::Instance i;
  i.track_id = 7;
  i.semantic_id = 10;
  i.point_count = 300;
  i.centroid = {1.5f, -2.0f, 0.25f};
  i.box_min = {1.0f, -3.0f, -1.0f};
  i.box_max = {2.0f, -1.0f, 1.5f};
  i.has_velocity = true;
  i.velocity = {3.0f, 0.5f, 0.0f};
  a.instances = {i, i};
  a.instances[1].track_id = 9;
  a.instances[1].has_velocity = false;
  return a;
}

class RosOutputTest : public DdsTest {
 protected:
  const QosProfile& publicProfile() const { return config_.profile("public"); }
  std::mt19937 rng_{7};
};

TEST_F(RosOutputTest, PublicTopicsAreNamedAndShapedForRos2) {
  EXPECT_EQ(config_.topic("labelled_points").name, "rt/pls4d/labelled_points");
  EXPECT_EQ(config_.topic("instances").name, "rt/pls4d/instances");
  EXPECT_FALSE(config_.topic("labelled_points").partitioned);
  EXPECT_FALSE(config_.topic("instances").partitioned);
  EXPECT_TRUE(config_.topic("raw_scan").partitioned);
  const QosProfile& p = publicProfile();
  EXPECT_EQ(p.reliability, Reliability::kBestEffort);
  EXPECT_EQ(p.history, History::kKeepLast);
  EXPECT_EQ(p.depth, 1);
  EXPECT_STREQ(sensor_msgs_msg_dds__PointCloud2__desc.m_typename, "sensor_msgs::msg::dds_::PointCloud2_");
  EXPECT_STREQ(pls4d_msgs_msg_dds__InstanceArray__desc.m_typename, "pls4d_msgs::msg::dds_::InstanceArray_");
}

TEST_F(RosOutputTest, PointCloud2AndInstancesRoundTripInTheDefaultPartition) {
  const PointCloud2 cloud = sampleCloud(rng_, 5000);
  Topic<PointCloud2> topic(participant(), uniqueTopic("rt/points"));
  Reader<PointCloud2> reader(topic, lossless());  // reliable reader, so the test never races
  Writer<PointCloud2> writer(topic, lossless());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
  writer.write(cloud);
  auto got = takeN(reader, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got.front(), cloud);

  const InstanceArray instances = sampleInstances();
  Topic<InstanceArray> itopic(participant(), uniqueTopic("rt/instances"));
  Reader<InstanceArray> ireader(itopic, lossless());
  Writer<InstanceArray> iwriter(itopic, lossless());
  ASSERT_TRUE(iwriter.waitForReaders(1, std::chrono::seconds(5)));
  iwriter.write(instances);
  auto igot = takeN(ireader, 1);
  ASSERT_EQ(igot.size(), 1u);
  EXPECT_EQ(igot.front(), instances);
}

// The serialised sample as a plain Cyclone reader receives it (dds_takecdr), without pls4d.
template <typename M>
std::vector<std::uint8_t> wireBytes(Participant& participant, const dds_topic_descriptor_t* desc, const M& message,
                                    const QosProfile& qos, const std::string& name) {
  Topic<M> topic(participant, name);
  Writer<M> writer(topic, qos);
  const dds_entity_t raw_topic = dds_create_topic(participant.handle(), desc, name.c_str(), nullptr, nullptr);
  EXPECT_GT(raw_topic, 0);
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  const dds_entity_t reader = dds_create_reader(participant.handle(), raw_topic, rq, nullptr);
  dds_delete_qos(rq);
  EXPECT_GT(reader, 0);
  EXPECT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
  writer.write(message);
  std::vector<std::uint8_t> bytes;
  for (int attempt = 0; attempt < 100 && bytes.empty(); ++attempt) {
    struct ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    if (dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) == 1) {
      bytes.resize(ddsi_serdata_size(sd));
      ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
      ddsi_serdata_unref(sd);
    } else {
      dds_sleepfor(DDS_MSECS(50));
    }
  }
  dds_delete(reader);
  return bytes;
}

TEST_F(RosOutputTest, WireBytesAreRos2Cdr) {
  const PointCloud2 cloud = sampleCloud(rng_, 1000);
  const auto points_wire = wireBytes(participant(), &sensor_msgs_msg_dds__PointCloud2__desc, cloud, lossless(),
                                     uniqueTopic("rt/wire_points"));
  ASSERT_FALSE(points_wire.empty()) << "no sample received";
  const auto expected = interop::encodeCdr(cloud);
  // XCDR1 pads the tail to 4 bytes on the wire; the encoder stops at the last field. Compare
  // the common part and require the rest to be padding.
  ASSERT_GE(points_wire.size(), expected.size());
  EXPECT_LT(points_wire.size() - expected.size(), 4u);
  EXPECT_TRUE(std::equal(expected.begin() + 4, expected.end(), points_wire.begin() + 4));
  EXPECT_EQ(points_wire[0], 0x00);
  EXPECT_EQ(points_wire[1], 0x01);  // CDR_LE, as ROS 2 writes it
  EXPECT_EQ(interop::decodePointCloud2Cdr(points_wire), cloud);

  const InstanceArray instances = sampleInstances();
  const auto instances_wire = wireBytes(participant(), &pls4d_msgs_msg_dds__InstanceArray__desc, instances,
                                        lossless(), uniqueTopic("rt/wire_instances"));
  ASSERT_FALSE(instances_wire.empty());
  const auto expected_instances = interop::encodeCdr(instances);
  ASSERT_GE(instances_wire.size(), expected_instances.size());
  EXPECT_TRUE(std::equal(expected_instances.begin() + 4, expected_instances.end(), instances_wire.begin() + 4));
  EXPECT_EQ(interop::decodeInstanceArrayCdr(instances_wire), instances);
}

TEST_F(RosOutputTest, CapturedWireBytesDecodeWithRosOwnDefinition) {
  PLS4D_REQUIRE_NODE_TOOLS();
  const PointCloud2 cloud = sampleCloud(rng_, 1000);
  const auto points_wire = wireBytes(participant(), &sensor_msgs_msg_dds__PointCloud2__desc, cloud, lossless(),
                                     uniqueTopic("rt/wire_node"));
  ASSERT_FALSE(points_wire.empty()) << "no sample received";
  // Foxglove's ROS 2 reader, with sensor_msgs/PointCloud2 as ROS 2 Humble defines it.
  pls4d::testing::TempDir dir("pls4d-wire");
  const auto file = dir.path() / "points.cdr";
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(points_wire.data()),
                                             static_cast<std::streamsize>(points_wire.size()));
  const std::string cmd = pls4d::testing::nodeExecutable() + " " + pls4d::testing::nodeToolsDir() + "/check_cdr.js " +
                          file.string() + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) output += buf;
  const int rc = pclose(pipe);
  ASSERT_EQ(rc, 0) << "node check_cdr.js failed (run scripts/setup for tests/node): " << output;
  EXPECT_NE(output.find("\"width\": 1000"), std::string::npos) << output;
  EXPECT_NE(output.find("\"point_step\": 24"), std::string::npos) << output;
}

}  // namespace
}  // namespace pls4d::transport::testing
