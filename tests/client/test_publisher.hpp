#pragma once
// A stand-in for pls4d's publisher of rt/pls4d/labelled_points, written with the C types idlc
// generates from idl/labelled_points.idl and Cyclone's C API, so that it can also send clouds
// pls4d never would (other layouts, missing fields, wrong lengths).
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pls4d_client_test {

struct Field {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 7;  // 6 UINT32, 7 FLOAT32
};

struct TestCloud {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  std::string frame_id = "velodyne";
  std::uint32_t width = 0, height = 1, point_step = 0;
  std::vector<Field> fields;
  std::vector<std::uint8_t> data;
};

struct TestPoint {
  float x = 0, y = 0, z = 0, intensity = 0;
  std::uint32_t label = 0, rgb = 0;
};

// Points of a few classes and instances (road, car x2, person, vegetation).
std::vector<TestPoint> samplePoints();
// Per raw class id: points, and distinct instance ids (> 0).
std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> classCounts(const std::vector<TestPoint>& points);
// pls4d's layout: x y z intensity label rgb, 24 bytes a point.
TestCloud pls4dLayout(const std::vector<TestPoint>& points);

class TestPublisher {
 public:
  // Reliable, keep last 16: the readers under test see every sample once they match.
  TestPublisher(std::uint32_t domain, const std::string& topic);
  ~TestPublisher();
  TestPublisher(const TestPublisher&) = delete;
  TestPublisher& operator=(const TestPublisher&) = delete;
  bool waitForReader(std::chrono::milliseconds timeout) const;
  void publish(const TestCloud& cloud) const;

 private:
  int participant_ = 0;
  int writer_ = 0;
};

// A topic name no other test process uses at the same time.
std::string uniqueTopic(const std::string& stem);

}  // namespace pls4d_client_test
