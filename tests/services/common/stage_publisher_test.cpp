#include <unistd.h>

#include <thread>

#include <gtest/gtest.h>

#include "pls4d/service/stage_publisher.hpp"
#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/reader.hpp"

namespace pls4d::service {
namespace {

constexpr std::uint32_t kTestDomain = 17;

transport::StageTiming timingOf(const std::string& stage, std::int64_t frame) {
  transport::StageTiming t;
  t.header.sensor_id = "s";
  t.header.frame = frame;
  t.stage = stage;
  return t;
}

// Takes until `count` samples arrived or 5 s passed.
template <typename M>
std::vector<M> takeAll(transport::Reader<M>& reader, std::size_t count) {
  std::vector<M> got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (got.size() < count && std::chrono::steady_clock::now() < deadline) {
    for (auto& m : reader.take()) got.push_back(std::move(m));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return got;
}

// Topic names of this test process alone: ctest runs the tests as parallel processes on one domain.
std::string topicName(const std::string& what) {
  return "pls4d_test/stage_publisher_" + what + "_" + std::to_string(getpid()) + "_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

// A stage whose results are themselves StageTimings keeps the test to one message type.
struct Fixture {
  transport::Participant participant{kTestDomain};
  transport::QosProfile qos;  // reliable, keep all
  transport::Topic<transport::StageTiming> out_topic{participant, topicName("out")};
  transport::Topic<transport::StageTiming> timing_topic{participant, topicName("timing")};
  transport::Writer<transport::StageTiming> out{out_topic, qos};
  transport::Writer<transport::StageTiming> timings{timing_topic, qos};
};

TEST(StagePublisherTest, FirstWriteWaitsForTheReaderSoNoResultIsLost) {
  transport::prepareTransport();
  Fixture f;
  transport::Reader<transport::StageTiming> timings(f.timing_topic, f.qos);
  ASSERT_TRUE(f.timings.waitForReaders(1, std::chrono::seconds(10)));
  StagePublisher<transport::StageTiming> publisher(f.out, f.timings, true, 1, 10.0);
  // The result reader appears 200 ms after the first publish starts: written without the wait,
  // the first results would be lost (volatile durability).
  std::unique_ptr<transport::Reader<transport::StageTiming>> results;
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    results = std::make_unique<transport::Reader<transport::StageTiming>>(f.out_topic, f.qos);
  });
  for (std::int64_t frame = 0; frame < 3; ++frame) {
    publisher.publish(timingOf("result", frame), timingOf("stage", frame), 100 + static_cast<std::size_t>(frame));
  }
  late.join();
  const auto got = takeAll(*results, 3);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got.front().header.frame, 0);
  EXPECT_EQ(takeAll(timings, 3).size(), 3u);
  EXPECT_EQ(publisher.frames(), 3u);
  EXPECT_EQ(publisher.bytesPerFrame(), 101u);
}

TEST(StagePublisherTest, PublishesWithoutTimingWhenTimingIsOff) {
  transport::prepareTransport();
  Fixture f;
  transport::Reader<transport::StageTiming> results(f.out_topic, f.qos), timings(f.timing_topic, f.qos);
  ASSERT_TRUE(f.timings.waitForReaders(1, std::chrono::seconds(10)));
  StagePublisher<transport::StageTiming> publisher(f.out, f.timings, false, 1, 10.0);
  publisher.publish(timingOf("result", 7), timingOf("stage", 7));
  ASSERT_EQ(takeAll(results, 1).size(), 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_TRUE(timings.take().empty());
  EXPECT_EQ(publisher.bytesPerFrame(), 0u);
}

TEST(StagePublisherTest, WithoutReadersItWaitsOnceThenPublishesAnyway) {
  transport::prepareTransport();
  Fixture f;
  StagePublisher<transport::StageTiming> publisher(f.out, f.timings, true, 1, 0.3);
  const auto start = std::chrono::steady_clock::now();
  publisher.publish(timingOf("result", 0), timingOf("stage", 0));
  const auto first = std::chrono::steady_clock::now() - start;
  publisher.publish(timingOf("result", 1), timingOf("stage", 1));
  const auto both = std::chrono::steady_clock::now() - start;
  EXPECT_GE(first, std::chrono::milliseconds(250));
  EXPECT_LT(both - first, std::chrono::milliseconds(250));  // the second write does not wait
  EXPECT_EQ(publisher.frames(), 2u);
}

// A reader whose service died and restarts is waited for: what is published meanwhile reaches
// the new reader instead of nobody.
TEST(StagePublisherTest, AReaderThatGoesAwayIsWaitedFor) {
  transport::prepareTransport();
  Fixture f;
  auto results = std::make_unique<transport::Reader<transport::StageTiming>>(f.out_topic, f.qos);
  ASSERT_TRUE(f.out.waitForReaders(1, std::chrono::seconds(10)));
  StagePublisher<transport::StageTiming> publisher(f.out, f.timings, false, 1, 10.0);
  publisher.publish(timingOf("result", 0), timingOf("stage", 0));
  ASSERT_EQ(takeAll(*results, 1).size(), 1u);
  results.reset();  // the reader's service dies
  const auto gone = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (f.out.matchedReaders() > 0 && std::chrono::steady_clock::now() < gone)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(f.out.matchedReaders(), 0);
  std::thread restart([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    results = std::make_unique<transport::Reader<transport::StageTiming>>(f.out_topic, f.qos);
  });
  const auto start = std::chrono::steady_clock::now();
  publisher.publish(timingOf("result", 1), timingOf("stage", 1));
  const auto waited = std::chrono::steady_clock::now() - start;
  restart.join();
  EXPECT_GE(waited, std::chrono::milliseconds(250));
  const auto got = takeAll(*results, 1);
  ASSERT_EQ(got.size(), 1u);  // volatile here: it came because the write waited
  EXPECT_EQ(got.front().header.frame, 1);
}

}  // namespace
}  // namespace pls4d::service
