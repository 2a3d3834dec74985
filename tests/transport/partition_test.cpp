#include "dds_fixture.hpp"

namespace pls4d::transport::testing {
namespace {

class PartitionTest : public DdsTest {};

TEST_F(PartitionTest, ReadersSeeOnlyTheirSensorsPartition) {
  Topic<StageTiming> topic(participant(), uniqueTopic("partitions"));
  Reader<StageTiming> reader_a(topic, lossless(), "sensor_a");
  Reader<StageTiming> reader_b(topic, lossless(), "sensor_b");
  Writer<StageTiming> writer_a(topic, lossless(), "sensor_a");
  Writer<StageTiming> writer_b(topic, lossless(), "sensor_b");
  ASSERT_TRUE(writer_a.waitForReaders(1, std::chrono::seconds(5)));
  ASSERT_TRUE(writer_b.waitForReaders(1, std::chrono::seconds(5)));
  EXPECT_EQ(reader_a.matchedWriters(), 1);
  EXPECT_EQ(reader_b.matchedWriters(), 1);

  constexpr int kEach = 5;
  for (int i = 0; i < kEach; ++i) {
    StageTiming a, b;
    a.header.sensor_id = "sensor_a";
    b.header.sensor_id = "sensor_b";
    a.header.frame = b.header.frame = static_cast<FrameIndex>(i);
    writer_a.write(a);
    writer_b.write(b);
  }
  const auto got_a = takeN(reader_a, kEach);
  const auto got_b = takeN(reader_b, kEach);
  ASSERT_EQ(got_a.size(), static_cast<std::size_t>(kEach));
  ASSERT_EQ(got_b.size(), static_cast<std::size_t>(kEach));
  for (const auto& m : got_a) EXPECT_EQ(m.header.sensor_id, "sensor_a");
  for (const auto& m : got_b) EXPECT_EQ(m.header.sensor_id, "sensor_b");
  EXPECT_TRUE(reader_a.take().empty());
  EXPECT_TRUE(reader_b.take().empty());
}

}  // namespace
}  // namespace pls4d::transport::testing
