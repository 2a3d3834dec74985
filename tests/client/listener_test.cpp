// pls4d_client::Listener against a publisher in this process (loopback config, domain 42): the
// clouds it returns, the layout read by field name and offset, samples it refuses (and that it
// goes on listening after them), and the domain taken from ROS_DOMAIN_ID.
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pls4d_client/listener.hpp>

#include "test_publisher.hpp"

namespace pls4d_client_test {
namespace {

constexpr std::uint32_t kDomain = 42;

TEST(ListenerTest, ReturnsTheScanWithItsValuesStampAndFrame) {
  const std::string topic = uniqueTopic("values");
  TestPublisher publisher(kDomain, topic);
  pls4d_client::ListenerOptions options;
  options.domain = kDomain;
  options.topic = topic;
  options.reliability = pls4d_client::Reliability::kReliable;
  pls4d_client::Listener listener(options);
  ASSERT_TRUE(publisher.waitForReader(std::chrono::seconds(10)));
  const auto points = samplePoints();
  TestCloud cloud = pls4dLayout(points);
  cloud.sec = 1234;
  cloud.nanosec = 500000000;
  cloud.frame_id = "lidar_top";
  publisher.publish(cloud);
  const auto scan = listener.next(std::chrono::seconds(10));
  ASSERT_TRUE(scan.has_value());
  EXPECT_EQ(scan->sec, 1234);
  EXPECT_EQ(scan->nanosec, 500000000u);
  EXPECT_EQ(scan->frame_id, "lidar_top");
  EXPECT_EQ(scan->cloud.header.frame_id, "lidar_top");
  EXPECT_EQ(scan->cloud.header.stamp, 1234500000u);  // PCL's microseconds
  ASSERT_EQ(scan->cloud.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = scan->cloud[i];
    ASSERT_EQ(p.x, points[i].x) << i;
    ASSERT_EQ(p.y, points[i].y) << i;
    ASSERT_EQ(p.z, points[i].z) << i;
    ASSERT_EQ(p.label, points[i].label) << i;
    ASSERT_EQ(p.rgba & 0xFFFFFFu, points[i].rgb) << i;
  }
  EXPECT_EQ(listener.rejectedSamples(), 0u);
  EXPECT_EQ(listener.matchedPublishers(), 1);
}

TEST(ListenerTest, ReadsTheLayoutByFieldNameAndOffset) {
  const std::string topic = uniqueTopic("layout");
  TestPublisher publisher(kDomain, topic);
  pls4d_client::ListenerOptions options;
  options.domain = kDomain;
  options.topic = topic;
  options.reliability = pls4d_client::Reliability::kReliable;
  pls4d_client::Listener listener(options);
  ASSERT_TRUE(publisher.waitForReader(std::chrono::seconds(10)));
  // 32-byte points, another order, an extra field and padding, rgb as UINT32.
  const auto points = samplePoints();
  TestCloud c;
  c.fields = {{"label", 0, 6}, {"ring", 4, 6}, {"rgb", 8, 6}, {"z", 12, 7}, {"y", 16, 7}, {"x", 20, 7}};
  c.point_step = 32;
  c.width = static_cast<std::uint32_t>(points.size());
  c.data.assign(points.size() * 32, 0xAB);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint8_t* d = c.data.data() + i * 32;
    std::memcpy(d, &points[i].label, 4);
    std::memcpy(d + 8, &points[i].rgb, 4);
    std::memcpy(d + 12, &points[i].z, 4);
    std::memcpy(d + 16, &points[i].y, 4);
    std::memcpy(d + 20, &points[i].x, 4);
  }
  publisher.publish(c);
  const auto scan = listener.next(std::chrono::seconds(10));
  ASSERT_TRUE(scan.has_value());
  ASSERT_EQ(scan->cloud.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(scan->cloud[i].x, points[i].x) << i;
    ASSERT_EQ(scan->cloud[i].z, points[i].z) << i;
    ASSERT_EQ(scan->cloud[i].label, points[i].label) << i;
    ASSERT_EQ(scan->cloud[i].rgba & 0xFFFFFFu, points[i].rgb) << i;
  }
}

TEST(ListenerTest, ReportsBadSamplesNamingTopicAndFieldAndKeepsListening) {
  const std::string topic = uniqueTopic("bad");
  TestPublisher publisher(kDomain, topic);
  std::vector<std::string> rejected;
  pls4d_client::ListenerOptions options;
  options.domain = kDomain;
  options.topic = topic;
  options.reliability = pls4d_client::Reliability::kReliable;
  options.on_rejected = [&](const std::string& m) { rejected.push_back(m); };
  pls4d_client::Listener listener(options);
  ASSERT_TRUE(publisher.waitForReader(std::chrono::seconds(10)));
  const auto points = samplePoints();

  TestCloud no_label = pls4dLayout(points);
  no_label.fields.erase(no_label.fields.begin() + 4);
  publisher.publish(no_label);
  TestCloud short_data = pls4dLayout(points);
  short_data.data.resize(short_data.data.size() - 24);
  publisher.publish(short_data);
  TestCloud float_label = pls4dLayout(points);
  float_label.fields[4].datatype = 7;
  publisher.publish(float_label);
  TestCloud good = pls4dLayout(points);
  good.sec = 7;
  publisher.publish(good);

  const auto scan = listener.next(std::chrono::seconds(10));
  ASSERT_TRUE(scan.has_value());
  EXPECT_EQ(scan->sec, 7);
  EXPECT_EQ(scan->cloud.size(), points.size());
  ASSERT_EQ(rejected.size(), 3u);
  EXPECT_EQ(listener.rejectedSamples(), 3u);
  for (const auto& m : rejected) EXPECT_NE(m.find(topic), std::string::npos) << m;
  EXPECT_NE(rejected[0].find("'label'"), std::string::npos) << rejected[0];
  EXPECT_NE(rejected[0].find("missing"), std::string::npos) << rejected[0];
  EXPECT_NE(rejected[1].find("'data'"), std::string::npos) << rejected[1];
  EXPECT_NE(rejected[1].find(std::to_string(points.size() * 24 - 24) + " bytes"), std::string::npos) << rejected[1];
  EXPECT_NE(rejected[1].find("width*height*point_step"), std::string::npos) << rejected[1];
  EXPECT_NE(rejected[2].find("'label'"), std::string::npos) << rejected[2];
  EXPECT_NE(rejected[2].find("FLOAT32"), std::string::npos) << rejected[2];
}

TEST(ListenerTest, NextReturnsNothingAfterItsTimeout) {
  pls4d_client::ListenerOptions options;
  options.domain = kDomain;
  options.topic = uniqueTopic("silent");
  pls4d_client::Listener listener(options);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(listener.next(std::chrono::milliseconds(150)).has_value());
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, std::chrono::milliseconds(140));
  EXPECT_LT(waited, std::chrono::seconds(3));
}

TEST(ListenerTest, TheDefaultDomainIsRosDomainIdOrZero) {
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(pls4d_client::defaultDomain(), 0u);
  setenv("ROS_DOMAIN_ID", "43", 1);
  EXPECT_EQ(pls4d_client::defaultDomain(), 43u);
  {
    pls4d_client::ListenerOptions options;
    options.topic = uniqueTopic("domain");
    EXPECT_EQ(pls4d_client::Listener(options).domain(), 43u);
  }
  for (const char* bad : {"abc", "7x", "-1", "233"}) {
    setenv("ROS_DOMAIN_ID", bad, 1);
    try {
      pls4d_client::defaultDomain();
      ADD_FAILURE() << bad << " accepted";
    } catch (const pls4d_client::Error& e) {
      EXPECT_NE(std::string(e.what()).find("ROS_DOMAIN_ID"), std::string::npos) << e.what();
    }
  }
  unsetenv("ROS_DOMAIN_ID");
}

}  // namespace
}  // namespace pls4d_client_test
