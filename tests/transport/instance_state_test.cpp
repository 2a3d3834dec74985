// Reader::readInstances, which `pls4d status` is built on: the newest sample of every key, left
// in the reader, and whether a writer still holds it.
#include <algorithm>
#include <thread>

#include "dds_fixture.hpp"

namespace pls4d::transport::testing {
namespace {

class InstanceStateTest : public DdsTest {
 protected:
  const QosProfile& status() const { return config_.profile("status"); }
};

ServiceStatus worker(const std::string& service, std::uint32_t pid, std::uint64_t frames) {
  ServiceStatus s;
  s.header.sensor_id = "s";
  s.service = service;
  s.host = "h";
  s.pid = pid;
  s.state = "ready";
  s.frames_processed = frames;
  return s;
}

// Reads until `count` instances are there (discovery and delivery take a moment).
template <typename M>
std::vector<InstanceSample<M>> readUntil(Reader<M>& r, std::size_t count, bool alive = true) {
  std::vector<InstanceSample<M>> got;
  for (int i = 0; i < 100; ++i) {
    got = r.readInstances();
    std::size_t matching = 0;
    for (const auto& g : got) matching += g.alive == alive ? 1 : 0;
    if (matching >= count) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return got;
}

TEST_F(InstanceStateTest, EachWorkerShowsItsNewestStatusAndReadingLeavesIt) {
  Topic<ServiceStatus> topic(participant(), uniqueTopic("status"));
  Reader<ServiceStatus> reader(topic, status());
  Writer<ServiceStatus> writer(topic, status());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
  writer.write(worker("tracker", 1, 5));
  writer.write(worker("tracker", 1, 6));  // keep_last 1: replaces the first
  writer.write(worker("inference", 2, 9));
  auto got = readUntil(reader, 2);
  ASSERT_EQ(got.size(), 2u);
  std::sort(got.begin(), got.end(), [](const auto& a, const auto& b) { return a.message.pid < b.message.pid; });
  EXPECT_EQ(got[0].message.frames_processed, 6u);
  EXPECT_EQ(got[1].message.service, "inference");
  EXPECT_TRUE(got[0].alive && got[1].alive);
  EXPECT_EQ(reader.readInstances().size(), 2u);  // still there
}

TEST_F(InstanceStateTest, ALateReaderGetsEveryWorkersStatus) {
  Topic<ServiceStatus> topic(participant(), uniqueTopic("status"));
  Writer<ServiceStatus> writer(topic, status());
  {
    Reader<ServiceStatus> first(topic, status());
    ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
    writer.write(worker("tracker", 1, 3));
    writer.write(worker("ego_align", 2, 4));
    ASSERT_EQ(readUntil(first, 2).size(), 2u);
  }
  Reader<ServiceStatus> late(topic, status());  // transient_local: `pls4d status` started later
  EXPECT_EQ(readUntil(late, 2).size(), 2u);
}

TEST_F(InstanceStateTest, AWriterThatGoesAwayLeavesItsLastSampleNotAlive) {
  Topic<ServiceStatus> topic(participant(), uniqueTopic("status"));
  Reader<ServiceStatus> reader(topic, status());
  {
    Writer<ServiceStatus> writer(topic, status());
    ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
    writer.write(worker("tracker", 1, 7));
    ASSERT_EQ(readUntil(reader, 1).size(), 1u);
  }
  const auto got = readUntil(reader, 1, /*alive=*/false);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_FALSE(got[0].alive);
  EXPECT_EQ(got[0].message.frames_processed, 7u);  // the last status stays readable
}

}  // namespace
}  // namespace pls4d::transport::testing
