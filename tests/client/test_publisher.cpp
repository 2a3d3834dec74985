#include "test_publisher.hpp"

#include <unistd.h>

#include <atomic>
#include <cstring>
#include <set>
#include <stdexcept>
#include <thread>

#include <dds/dds.h>

#include "labelled_points.h"

namespace pls4d_client_test {
namespace {

int checked(int rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error(what + ": " + dds_strretcode(rc));
  return rc;
}

}  // namespace

std::vector<TestPoint> samplePoints() {
  std::vector<TestPoint> points;
  const auto add = [&](std::size_t n, std::uint32_t cls, std::uint32_t instance) {
    for (std::size_t i = 0; i < n; ++i) {
      const float f = static_cast<float>(points.size());
      points.push_back({f * 0.01f, -f * 0.02f, 1.5f + f * 0.001f, 0.25f, cls | (instance << 16),
                        0x00102030u + static_cast<std::uint32_t>(points.size())});
    }
  };
  add(300, 40, 0);  // road
  add(120, 10, 1);  // car 1
  add(80, 10, 2);   // car 2
  add(50, 30, 3);   // person
  add(50, 70, 0);   // vegetation
  return points;
}

std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> classCounts(const std::vector<TestPoint>& points) {
  std::map<std::uint32_t, std::pair<std::size_t, std::set<std::uint32_t>>> acc;
  for (const auto& p : points) {
    auto& a = acc[p.label & 0xFFFFu];
    ++a.first;
    if (p.label >> 16) a.second.insert(p.label >> 16);
  }
  std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> out;
  for (const auto& [cls, a] : acc) out[cls] = {a.first, a.second.size()};
  return out;
}

TestCloud pls4dLayout(const std::vector<TestPoint>& points) {
  TestCloud c;
  c.fields = {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"intensity", 12, 7}, {"label", 16, 6}, {"rgb", 20, 7}};
  c.point_step = 24;
  c.width = static_cast<std::uint32_t>(points.size());
  c.data.resize(points.size() * 24);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    std::uint8_t* d = c.data.data() + i * 24;
    std::memcpy(d, &p.x, 4);
    std::memcpy(d + 4, &p.y, 4);
    std::memcpy(d + 8, &p.z, 4);
    std::memcpy(d + 12, &p.intensity, 4);
    std::memcpy(d + 16, &p.label, 4);
    std::memcpy(d + 20, &p.rgb, 4);
  }
  return c;
}

TestPublisher::TestPublisher(std::uint32_t domain, const std::string& topic) {
  participant_ = checked(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant");
  const int t = checked(dds_create_topic(participant_, &sensor_msgs_msg_dds__PointCloud2__desc, topic.c_str(), nullptr,
                                         nullptr),
                        "dds_create_topic " + topic);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 16);
  writer_ = dds_create_writer(participant_, t, qos, nullptr);
  dds_delete_qos(qos);
  checked(writer_, "dds_create_writer " + topic);
}

TestPublisher::~TestPublisher() { (void)dds_delete(participant_); }

bool TestPublisher::waitForReader(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    dds_publication_matched_status_t s{};
    checked(dds_get_publication_matched_status(writer_, &s), "dds_get_publication_matched_status");
    if (s.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

void TestPublisher::publish(const TestCloud& c) const {
  std::vector<sensor_msgs_msg_dds__PointField_> fields(c.fields.size());
  for (std::size_t i = 0; i < c.fields.size(); ++i)
    fields[i] = {const_cast<char*>(c.fields[i].name.c_str()), c.fields[i].offset, c.fields[i].datatype, 1};
  // Borrowed buffers (_release = false): Cyclone only reads them while writing.
  sensor_msgs_msg_dds__PointCloud2_ msg{};
  msg.header_.stamp_.sec_ = c.sec;
  msg.header_.stamp_.nanosec_ = c.nanosec;
  msg.header_.frame_id_ = const_cast<char*>(c.frame_id.c_str());
  msg.height_ = c.height;
  msg.width_ = c.width;
  msg.fields_._length = msg.fields_._maximum = static_cast<std::uint32_t>(fields.size());
  msg.fields_._buffer = fields.data();
  msg.fields_._release = false;
  msg.is_bigendian_ = false;
  msg.point_step_ = c.point_step;
  msg.row_step_ = c.point_step * c.width;
  msg.data_._length = msg.data_._maximum = static_cast<std::uint32_t>(c.data.size());
  msg.data_._buffer = const_cast<std::uint8_t*>(c.data.data());
  msg.data_._release = false;
  msg.is_dense_ = true;
  checked(dds_write(writer_, &msg), "dds_write");
}

std::string uniqueTopic(const std::string& stem) {
  static std::atomic<int> counter{0};
  return "rt/pls4d/" + stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
}

}  // namespace pls4d_client_test
