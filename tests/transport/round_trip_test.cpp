#include <cstring>

#include "dds_fixture.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::transport::testing {
namespace {

class RoundTripTest : public DdsTest {
 protected:
  template <typename M>
  M roundTrip(const M& sent, const std::string& base) {
    Topic<M> topic(participant(), uniqueTopic(base));
    Reader<M> reader(topic, lossless());
    Writer<M> writer(topic, lossless());
    EXPECT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
    writer.write(sent);
    auto got = takeN(reader, 1);
    if (got.size() != 1) {
      ADD_FAILURE() << "nothing received on " << topic.name();
      return M{};
    }
    return got.front();
  }
  std::mt19937 rng_{42};
};

TEST_F(RoundTripTest, TwoMegabyteRawScanArrivesBitExact) {
  RawScan m;
  m.header = seededHeader(rng_, "lidar_front", 12);
  m.cloud = PointCloud(seededFloats(rng_, 131072 * 4));  // 2 MiB of x, y, z, r
  m.cloud.time() = seededFloats(rng_, 131072);
  const RawScan got = roundTrip(m, "raw");
  EXPECT_EQ(got, m);
  ASSERT_EQ(got.cloud.raw().size(), m.cloud.raw().size());
  EXPECT_EQ(std::memcmp(got.cloud.data(), m.cloud.data(), m.cloud.raw().size() * sizeof(float)), 0);
}

TEST_F(RoundTripTest, RawScanWithoutTimeStaysWithoutTime) {
  RawScan m;
  m.header = seededHeader(rng_, "s", 0);
  m.cloud = PointCloud(seededFloats(rng_, 400));
  const RawScan got = roundTrip(m, "raw_notime");
  EXPECT_FALSE(got.cloud.hasTime());
  EXPECT_EQ(got, m);
}

TEST_F(RoundTripTest, ScanPoseKeepsPoseOriginAndRangeInDoublePrecision) {
  ScanPose m;
  m.header = seededHeader(rng_, "s", 3);
  m.origin = Eigen::Vector3d(456789.123456789, 5432109.87654321, 101.25);
  m.pose = Pose(Eigen::AngleAxisd(0.123456789012345, Eigen::Vector3d(0.1, 0.2, 0.9).normalized()));
  m.pose.translation() = Eigen::Vector3d(1234.56789012345, -98.7654321, 0.000001234);
  m.min_range = 0.9000000000000001;
  m.max_range = 119.99999999999999;
  EXPECT_EQ(roundTrip(m, "scan_pose"), m);
}

TEST_F(RoundTripTest, GroundTruthLabelsArriveBitExact) {
  GroundTruthLabels m;
  m.header = seededHeader(rng_, "s", 4);
  m.labels = seededUints(rng_, 120000);
  EXPECT_EQ(roundTrip(m, "gt"), m);
}

TEST_F(RoundTripTest, Volume4DArrivesBitExact) {
  Volume4D m;
  m.header = seededHeader(rng_, "s", 5);
  m.num_scans = 4;
  m.scan_frames = seededUints(rng_, 4);
  const std::size_t n = 5000;
  m.scan_points = seededUints(rng_, 4);
  m.xyz = seededFloats(rng_, n * 3);
  m.current_invalid = seededUints(rng_, 300);
  m.past_source_index = seededUints(rng_, n / 2);
  for (const auto u : seededUints(rng_, n)) m.remission.push_back(static_cast<std::uint8_t>(u));
  m.sensor_pose.linear() = Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m.sensor_pose.translation() = Eigen::Vector3d(1234.5678, -9.87654321, 0.125);
  const auto back = roundTrip(m, "volume");
  EXPECT_EQ(back.remission, m.remission);
  EXPECT_EQ(back, m);
}

TEST_F(RoundTripTest, NetworkOutputArrivesBitExact) {
  NetworkOutput m;
  m.header = seededHeader(rng_, "s", 6);
  const std::size_t n = 3000;
  m.scan_frames = seededUints(rng_, 4);
  m.scan_points = seededUints(rng_, 4);
  m.current_invalid = seededUints(rng_, 200);
  m.past_source_index = seededUints(rng_, n / 2);
  m.semantic_class = seededBytes(rng_, n);
  // Objectness, positions and embedding rows come for the thing points (classes 1..8) only,
  // variance rows for the seed candidates among them.
  std::size_t things = 0;
  for (const auto c : m.semantic_class) things += c >= 1 && c <= 8;
  m.objectness = seededFloats(rng_, things);
  m.xyz = seededFloats(rng_, things * 3);
  m.embedding_dim = 8;
  m.embedding = seededFloats(rng_, things * 8);
  m.variance_dim = 12;
  m.variance = seededFloats(rng_, (things / 3) * 12);
  m.seed_min_objectness = 0.3f;
  m.seeds_current_scan_only = true;
  EXPECT_EQ(roundTrip(m, "netout"), m);
  // Variance rows that are no whole rows, or more than the things, are refused on arrival.
  m.variance.push_back(1.f);
  EXPECT_THROW(roundTrip(m, "netout_bad"), Error);
}

TEST_F(RoundTripTest, LabelledScanArrivesBitExact) {
  LabelledScan m;
  m.header = seededHeader(rng_, "s", 7);
  const std::size_t n = 10000;
  m.semantic_class = seededBytes(rng_, n);
  m.instance_id = seededUints(rng_, n);
  m.invalid_points = 17;
  EXPECT_EQ(roundTrip(m, "labelled"), m);
}

TEST_F(RoundTripTest, ScanFeedbackArrivesBitExact) {
  ScanFeedback m;
  m.header = seededHeader(rng_, "s", 9);
  const std::size_t n = 10000;
  m.semantic_class = seededBytes(rng_, n);
  m.objectness = seededFloats(rng_, n);
  EXPECT_EQ(roundTrip(m, "feedback"), m);
  m.skipped = true;
  m.semantic_class.clear();
  m.objectness.clear();
  EXPECT_EQ(roundTrip(m, "feedback_skip"), m);
}

// The skip mark crosses DDS on the three messages that carry it (and an unmarked one stays so).
TEST_F(RoundTripTest, TheSkippedMarkArrives) {
  Volume4D v;
  v.header = seededHeader(rng_, "s", 8);
  v.current_scan_size = 123;
  v.skipped = true;
  EXPECT_EQ(roundTrip(v, "volume_skip"), v);
  NetworkOutput o;
  o.header = v.header;
  o.current_scan_size = 123;
  o.skipped = true;
  EXPECT_EQ(roundTrip(o, "netout_skip"), o);
  LabelledScan l;
  l.header = v.header;
  l.semantic_class.assign(3, 0);
  l.instance_id.assign(3, 0);
  l.skipped = true;
  EXPECT_TRUE(roundTrip(l, "labelled_skip").skipped);
  l.skipped = false;
  EXPECT_FALSE(roundTrip(l, "labelled_noskip").skipped);
}

TEST_F(RoundTripTest, MetricsReportArrivesExactly) {
  MetricsReport m;
  m.header = seededHeader(rng_, "s", 8);
  m.frames_evaluated = 9;
  m.names = {"LSTQ", "S_assoc", "S_cls", "IoU_Th", "IoU_St"};
  for (std::size_t i = 0; i < m.names.size(); ++i) m.values.push_back(std::uniform_real_distribution<double>()(rng_));
  EXPECT_EQ(roundTrip(m, "metrics"), m);
}

TEST_F(RoundTripTest, StageTimingArrivesExactly) {
  StageTiming m;
  m.header = seededHeader(rng_, "s", 9);
  m.stage = "clustering";
  m.processing_ms = std::uniform_real_distribution<double>(0, 100)(rng_);
  m.latency_ms = std::uniform_real_distribution<double>(0, 100)(rng_);
  EXPECT_EQ(roundTrip(m, "timing"), m);
}

TEST_F(RoundTripTest, ServiceStatusArrivesExactly) {
  ServiceStatus m;
  m.header = seededHeader(rng_, "s", 41);
  m.header.trace.clear();
  m.service = "volume_sampler";
  m.host = "edge-07";
  m.pid = 4242;
  m.state = "waiting";
  m.frames_processed = 41;
  m.frames_dropped = 2;
  m.started_ns = 1'700'000'000'000'000'000;
  m.stamp_ns = m.started_ns + 5'000'000'000;
  m.busy_since_ns = m.stamp_ns - 1'000'000;
  m.last_error = std::string(255, 'e');
  EXPECT_EQ(roundTrip(m, "status"), m);
}

TEST_F(RoundTripTest, OverlongSensorIdIsRejectedBeforeSending) {
  Topic<StageTiming> topic(participant(), uniqueTopic("long_id"));
  Writer<StageTiming> writer(topic, lossless());
  StageTiming m;
  m.header.sensor_id = std::string(65, 'x');
  try {
    writer.write(m);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_EQ(e.where(), "header.sensor_id");
  }
}

TEST_F(RoundTripTest, MetricsWithMismatchedNamesAndValuesAreRejected) {
  Topic<MetricsReport> topic(participant(), uniqueTopic("bad_metrics"));
  Writer<MetricsReport> writer(topic, lossless());
  MetricsReport m;
  m.names = {"LSTQ"};
  EXPECT_THROW(writer.write(m), Error);
}

}  // namespace
}  // namespace pls4d::transport::testing
