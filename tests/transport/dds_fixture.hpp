#pragma once
// Shared set-up of the DDS tests: the shipped loopback config, a test-only domain, seeded
// messages and a blocking take with a deadline.
#include <chrono>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/messages.hpp"
#include "pls4d/transport/participant.hpp"
#include "pls4d/transport/qos.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/waitset.hpp"
#include "pls4d/transport/writer.hpp"
#include "test_topics.hpp"

namespace pls4d::transport::testing {

// Tests talk on their own domain so a running pipeline (domain 0) never sees them.
inline constexpr std::uint32_t kTestDomain = 17;

class DdsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    prepareTransport();
    participant_ = std::make_unique<Participant>(kTestDomain);
    config_ = loadDefaultTransportConfig();
  }
  void TearDown() override { participant_.reset(); }

  Participant& participant() { return *participant_; }
  const QosProfile& lossless() const { return config_.profile("lossless"); }

  // Takes until `count` samples arrived or `timeout` passed.
  template <typename M>
  std::vector<M> takeN(Reader<M>& reader, std::size_t count,
                       std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    WaitSet ws(participant());
    ws.attach(reader);
    std::vector<M> got;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (got.size() < count && std::chrono::steady_clock::now() < deadline) {
      ws.wait(std::chrono::milliseconds(100));
      for (auto& m : reader.take(count - got.size())) got.push_back(std::move(m));
    }
    return got;
  }

  std::unique_ptr<Participant> participant_;
  TransportConfig config_;
};

inline Header seededHeader(std::mt19937& rng, const std::string& sensor, FrameIndex frame) {
  Header h;
  h.sensor_id = sensor;
  h.sequence = "08";
  h.frame = frame;
  h.sensor_stamp_ns = std::uniform_int_distribution<std::int64_t>(0, std::int64_t{1} << 62)(rng);
  h.trace = {{"scan_ingest", h.sensor_stamp_ns + 1, h.sensor_stamp_ns + 2}, {"ego_align", 5, 6}};
  return h;
}

inline std::vector<float> seededFloats(std::mt19937& rng, std::size_t n) {
  std::normal_distribution<float> d(0.0f, 30.0f);
  std::vector<float> v(n);
  for (auto& x : v) x = d(rng);
  return v;
}

inline std::vector<std::uint32_t> seededUints(std::mt19937& rng, std::size_t n) {
  std::vector<std::uint32_t> v(n);
  for (auto& x : v) x = static_cast<std::uint32_t>(rng());
  return v;
}

inline std::vector<std::uint8_t> seededBytes(std::mt19937& rng, std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (auto& x : v) x = static_cast<std::uint8_t>(rng() % 20);
  return v;
}

}  // namespace pls4d::transport::testing
