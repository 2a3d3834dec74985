#include <atomic>
#include <thread>

#include "dds_fixture.hpp"

namespace pls4d::transport::testing {
namespace {

using Clock = std::chrono::steady_clock;

class BackpressureTest : public DdsTest {};

TEST_F(BackpressureTest, ReliableKeepAllLosesNothingWithASlowReader) {
  const QosProfile qos = lossless();
  ASSERT_GT(qos.max_samples, 0);
  Topic<RawScan> topic(participant(), uniqueTopic("burst"));
  Reader<RawScan> reader(topic, qos);
  Writer<RawScan> writer(topic, qos);
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));

  constexpr int kBurst = 200;
  constexpr auto kReaderDelay = std::chrono::milliseconds(3);
  const auto start = Clock::now();
  std::atomic<bool> writer_ok{true};
  Clock::duration writer_time{};
  std::thread producer([&] {
    try {
      RawScan m;
      m.header.sensor_id = "s";
      m.cloud = PointCloud(std::vector<float>(4000, 1.0f));
      for (int i = 0; i < kBurst; ++i) {
        m.header.frame = static_cast<FrameIndex>(i);
        writer.write(m);
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      writer_ok = false;
    }
    writer_time = Clock::now() - start;
  });

  std::vector<FrameIndex> frames;
  WaitSet ws(participant());
  ws.attach(reader);
  const auto deadline = start + std::chrono::seconds(30);
  while (frames.size() < static_cast<std::size_t>(kBurst) && Clock::now() < deadline) {
    ws.wait(std::chrono::milliseconds(100));
    if (auto m = reader.takeOne()) {
      frames.push_back(m->header.frame);
      std::this_thread::sleep_for(kReaderDelay);  // a slow stage
    }
  }
  producer.join();
  ASSERT_TRUE(writer_ok);
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kBurst));
  for (int i = 0; i < kBurst; ++i) EXPECT_EQ(frames[static_cast<std::size_t>(i)], static_cast<FrameIndex>(i));
  // The writer can only run ahead by the reader's resource limits, so it was held back by
  // roughly (burst - limit) reader delays.
  const auto min_blocked = (kBurst - 4 * qos.max_samples) * kReaderDelay;
  EXPECT_GE(writer_time, min_blocked) << "writer was not held back: no backpressure";
}

}  // namespace
}  // namespace pls4d::transport::testing
