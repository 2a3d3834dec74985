// What a service restarted after a crash gets back: the lossless profile with
// transient_local durability keeps, per instance, the last durable_depth samples for a reader
// that joins late, while the writer still blocks on a slow reader (keep_all backpressure)
// and never on the kept history. A late reader whose cache is smaller than durable_depth gets
// only its cache's worth (Cyclone does not resend the rest), so the profile loader refuses that.
#include <chrono>

#include "dds_fixture.hpp"

namespace pls4d::transport::testing {
namespace {

class DurabilityTest : public DdsTest {};

QosProfile durable(QosProfile p, int depth) {
  p.durability = Durability::kTransientLocal;
  p.durable_depth = depth;
  return p;
}

TEST_F(DurabilityTest, ALateReaderGetsTheLastDurableDepthSamplesAndTheWriterNeverWaitsForThem) {
  const QosProfile qos = durable(lossless(), 8);
  ASSERT_GE(qos.max_samples, 8);  // a late reader's cache must hold what it is sent
  Topic<RawScan> topic(participant(), uniqueTopic("durable"));
  Writer<RawScan> writer(topic, qos, "s");
  {
    Reader<RawScan> first(topic, qos, "s");
    ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
    RawScan m;
    m.header.sensor_id = "s";
    m.cloud = PointCloud(std::vector<float>(400, 1.0f));
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t got = 0;
    for (FrameIndex f = 0; f < 30; ++f) {
      m.header.frame = f;
      writer.write(m);
      got += takeN(first, 1, std::chrono::seconds(5)).size();
    }
    EXPECT_EQ(got, 30u);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  }  // the first reader dies
  Reader<RawScan> late(topic, qos, "s");
  const auto again = takeN(late, 30, std::chrono::seconds(3));
  std::string frames;
  for (const auto& m : again) frames += std::to_string(m.header.frame) + " ";
  ASSERT_EQ(again.size(), 8u) << frames;
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].header.frame, 22u + i);
}

}  // namespace
}  // namespace pls4d::transport::testing
