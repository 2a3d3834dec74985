#include <unistd.h>

#include <atomic>
#include <future>
#include <set>
#include <thread>

#include "dds_fixture.hpp"
#include "pls4d/testing/process.hpp"
#include "pls4d/testing/test_paths.hpp"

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

// A service whose input reader is full (it is busy writing and takes its input afterwards)
// must still complete those writes. Cyclone by default delivers a remote sample on the thread
// that receives the socket, and retries a reliable sample into a full reader there until it
// fits; that thread also reads the acknowledgements of this process's writers, so a large
// write (past the writer's unacknowledged-bytes mark) waited for an acknowledgement nobody
// read until max_blocking_time_ms: the six services' closed loop stood still that way when
// scans were replayed as fast as they could be sent. The shipped cyclonedds.xml delivers
// through a delivery queue instead, so the receiving thread keeps reading.
TEST_F(BackpressureTest, AFullReaderDoesNotStopItsProcessFromHearingAcknowledgements) {
  const QosProfile qos = lossless();
  ASSERT_GT(qos.max_samples, 0);
  const std::string flood_name = uniqueTopic("flood"), reply_name = uniqueTopic("reply");
  Topic<RawScan> flood_topic(participant(), flood_name);
  Topic<RawScan> reply_topic(participant(), reply_name);
  Reader<RawScan> flood(flood_topic, qos);
  QosProfile reply_qos = qos;
  reply_qos.max_blocking_time_ms = 3000;
  Writer<RawScan> replies(reply_topic, reply_qos);

  const int flood_count = qos.max_samples + 8, reply_count = 4;
  pls4d::testing::TempDir tmp("pls4d-flood");
  const std::string command = std::string(PLS4D_FLOOD_PEER) + " " + std::to_string(kTestDomain) + " " + flood_name +
                              " " + reply_name + " " + std::to_string(flood_count) + " " + std::to_string(reply_count);
  auto peer = std::async(std::launch::async,
                         [&] { return pls4d::testing::runLogged(command, tmp.path() / "flood_peer.log"); });
  ASSERT_TRUE(replies.waitForReaders(1, std::chrono::seconds(10)));
  ASSERT_TRUE(flood.waitForWriters(1, std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the flood fills the reader

  // Samples of 2.4 MB, each past Cyclone's high-water mark of unacknowledged bytes (500 kB), so
  // every write after the first waits for the peer's acknowledgement of the one before.
  RawScan m;
  m.header.sensor_id = "reply";
  m.cloud = PointCloud(std::vector<float>(600000, 2.0f));
  // With the acknowledgements unheard, the second write blocks for max_blocking_time_ms and throws.
  for (int i = 0; i < reply_count; ++i) {
    m.header.frame = static_cast<FrameIndex>(i);
    ASSERT_NO_THROW(replies.write(m)) << "reply " << i << " with the input reader full";
  }

  // Every flood sample arrives. A sample the peer wrote before this reader knew its writer can
  // come twice (live, and again as the transient-local history), so frames are counted once.
  std::set<FrameIndex> frames;
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (frames.size() < static_cast<std::size_t>(flood_count) && Clock::now() < deadline)
    for (const auto& f : takeN(flood, 1, std::chrono::milliseconds(200))) frames.insert(f.header.frame);
  EXPECT_EQ(frames.size(), static_cast<std::size_t>(flood_count));
  EXPECT_EQ(frames.empty() ? -1 : static_cast<int>(*frames.rbegin()), flood_count - 1);
  const auto result = peer.get();
  EXPECT_EQ(result.rc, 0) << result.out;
}

}  // namespace
}  // namespace pls4d::transport::testing
