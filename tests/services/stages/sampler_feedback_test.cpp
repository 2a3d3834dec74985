// The feedback loop's timeout with a real volume_sampler process: feedback withheld, the sampler
// still publishes after feedback_timeout_ms, with the late past scan sampled by stand-ins, so the
// window keeps its scans (and says so on pls4d/stage_timing); feedback given, it is used.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <random>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "pls4d/alignment/aligner.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/waitset.hpp"
#include "pls4d/transport/writer.hpp"

extern char** environ;

namespace pls4d {
namespace {

constexpr std::uint32_t kTestDomain = 17;
constexpr int kTimeoutMs = 300;
using Clock = std::chrono::steady_clock;

class Child {
 public:
  explicit Child(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

// A scan as scan_ingest and ego_align send it: its points, and its pose beside them.
struct ScanAndPose {
  transport::RawScan scan;
  transport::ScanPose pose;
};

ScanAndPose scanAndPose(alignment::Aligner& aligner, FrameIndex frame, const std::string& sensor) {
  std::mt19937 rng(100 + frame);
  std::uniform_real_distribution<float> u(-20.f, 20.f);
  ScanAndPose m;
  m.scan.header.sensor_id = sensor;
  m.scan.header.sequence = "00";
  m.scan.header.frame = frame;
  m.scan.cloud = PointCloud(3000);
  for (std::size_t i = 0; i < m.scan.cloud.size(); ++i) {
    float* p = m.scan.cloud.data() + i * PointCloud::kStride;
    p[0] = u(rng), p[1] = u(rng), p[2] = u(rng) * 0.1f, p[3] = 0.5f;
  }
  m.pose.header = m.scan.header;
  m.pose.pose.translation() = Eigen::Vector3d(1.0 * frame, 0.0, 0.0);
  m.pose.origin = aligner.locate({"00", frame}, m.pose.pose);
  m.pose.min_range = aligner.options().min_range;
  m.pose.max_range = aligner.options().max_range;
  return m;
}

transport::ScanFeedback feedbackFor(const ScanAndPose& sent) {
  transport::ScanFeedback fb;
  fb.header = sent.scan.header;
  const std::size_t n = sent.scan.cloud.size();
  fb.semantic_class.assign(n, 1);  // car: a thing
  fb.objectness.assign(n, 0.5f);
  return fb;
}

// A volume_sampler process with the topics a test drives it through, on its own sensor key.
struct SamplerUnderTest {
  explicit SamplerUnderTest(const std::string& name, const std::vector<std::string>& flags)
      : sensor(name + "_" + std::to_string(getpid())),
        participant((transport::prepareTransport(), kTestDomain)),
        config(transport::loadDefaultTransportConfig()),
        scan_topic(participant, config.topic("raw_scan").name),
        pose_topic(participant, config.topic("scan_pose").name),
        fb_topic(participant, config.topic("feedback").name),
        out_topic(participant, config.topic("volume").name),
        timing_topic(participant, config.topic("stage_timing").name),
        raw(scan_topic, config.topicProfile("raw_scan"), sensor),
        poses(pose_topic, config.topicProfile("scan_pose"), sensor),
        feedback(fb_topic, config.topicProfile("feedback"), sensor),
        volumes(out_topic, config.topicProfile("volume"), sensor),
        timings(timing_topic, config.topicProfile("stage_timing"), sensor),
        sampler(args(sensor, flags)) {}
  static std::vector<std::string> args(const std::string& sensor, const std::vector<std::string>& flags) {
    const auto bin = testing::binaryDir() / "services" / "volume_sampler" / "volume_sampler";
    std::vector<std::string> a{bin.string(), "--domain", std::to_string(kTestDomain), "--sensor", sensor,
                               "--log-level", "warn"};
    a.insert(a.end(), flags.begin(), flags.end());
    return a;
  }
  // Takes volumes into `got` until it holds n (20 s at most).
  void collect(std::vector<transport::Volume4D>& got, std::size_t n) {
    const auto deadline = Clock::now() + std::chrono::seconds(20);
    while (got.size() < n && Clock::now() < deadline) {
      for (auto& v : volumes.take(8)) got.push_back(std::move(v));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // The sampler started and matched every topic.
  bool connected() {
    return sampler.started() && raw.waitForReaders(1, std::chrono::seconds(30)) &&
           poses.waitForReaders(1, std::chrono::seconds(30)) &&
           feedback.waitForReaders(1, std::chrono::seconds(30)) && volumes.waitForWriters(1, std::chrono::seconds(30));
  }

  std::string sensor;
  transport::Participant participant;
  transport::TransportConfig config;
  // A scan's points, then its pose (ego_align's comes after scan_ingest's).
  void write(const ScanAndPose& s) {
    raw.write(s.scan);
    poses.write(s.pose);
  }

  transport::Topic<transport::RawScan> scan_topic;
  transport::Topic<transport::ScanPose> pose_topic;
  transport::Topic<transport::ScanFeedback> fb_topic;
  transport::Topic<transport::Volume4D> out_topic;
  transport::Topic<transport::StageTiming> timing_topic;
  transport::Writer<transport::RawScan> raw;
  transport::Writer<transport::ScanPose> poses;
  transport::Writer<transport::ScanFeedback> feedback;
  transport::Reader<transport::Volume4D> volumes;
  transport::Reader<transport::StageTiming> timings;
  Child sampler;
};

TEST(SamplerFeedbackTest, LateFeedbackKeepsTheWindowWithStandInsAfterTheTimeout) {
  SamplerUnderTest t("sampler_feedback_test", {"--feedback-timeout-ms", std::to_string(kTimeoutMs)});
  ASSERT_TRUE(t.connected());
  const std::string& sensor = t.sensor;
  auto& feedback = t.feedback;
  auto& volumes = t.volumes;
  auto& timings = t.timings;

  transport::WaitSet ws(t.participant);
  ws.attach(volumes);
  auto next = [&]() -> std::optional<transport::Volume4D> {
    const auto deadline = Clock::now() + std::chrono::seconds(20);
    while (Clock::now() < deadline) {
      if (auto v = volumes.takeOne()) return v;
      ws.wait(std::chrono::milliseconds(50));
    }
    return std::nullopt;
  };
  alignment::Aligner aligner;
  std::vector<ScanAndPose> sent;
  for (FrameIndex f = 0; f < 3; ++f) sent.push_back(scanAndPose(aligner, f, sensor));

  t.write(sent[0]);
  const auto v0 = next();
  ASSERT_TRUE(v0);
  EXPECT_EQ(v0->num_scans, 1u);

  // Frame 0's predictions withheld: frame 1 waits for them, then goes out with frame 0 sampled
  // by stand-ins (uniform: no scan of the window has predictions), not alone.
  const auto t1 = Clock::now();
  t.write(sent[1]);
  const auto v1 = next();
  ASSERT_TRUE(v1);
  const auto waited_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
  EXPECT_EQ(v1->header.frame, 1u);
  EXPECT_EQ(v1->num_scans, 2u) << "the late past scan left the window";
  EXPECT_GT(v1->past_source_index.size(), 0u) << "no past points sampled";
  EXPECT_GE(waited_ms, kTimeoutMs * 0.9) << "published before the feedback timeout";
  bool late_reported = false;
  for (int i = 0; i < 40 && !late_reported; ++i) {
    for (const auto& t : timings.take(64))
      late_reported = late_reported || (t.stage == "volume_sampler.feedback_late" && t.header.frame == 1);
    if (!late_reported) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(late_reported);

  // Feedback of frames 0 and 1 given: frame 2's volume holds the whole window.
  feedback.write(feedbackFor(sent[0]));
  feedback.write(feedbackFor(sent[1]));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  t.write(sent[2]);
  const auto v2 = next();
  ASSERT_TRUE(v2);
  EXPECT_EQ(v2->num_scans, 3u);
  EXPECT_GT(v2->past_source_index.size(), 0u) << "no past points sampled";
}

// Behind the sensor (max_backlog 1): scans queue while the one in hand waits for feedback; the
// sampler skips to the newest ones, and each skipped scan goes out marked (an empty volume,
// skipped = true, a "volume_sampler.skipped" timing) and still joins the next volume's window.
TEST(SamplerFeedbackTest, BehindTheSensorItSkipsToTheNewestScansAndMarksTheSkippedOnes) {
  SamplerUnderTest t("sampler_skip_test", {"--feedback-timeout-ms", "1500", "--max-backlog", "1"});
  ASSERT_TRUE(t.connected());
  const std::string& sensor = t.sensor;
  auto& timings = t.timings;

  alignment::Aligner aligner;
  std::vector<ScanAndPose> sent;
  for (FrameIndex f = 0; f < 6; ++f) sent.push_back(scanAndPose(aligner, f, sensor));
  std::vector<transport::Volume4D> got;
  auto collect = [&](std::size_t n) { t.collect(got, n); };
  t.write(sent[0]);
  collect(1);
  ASSERT_EQ(got.size(), 1u);
  // Frame 0's predictions withheld: frame 1 waits (1.5 s) while frames 2-5 arrive behind it.
  for (FrameIndex f = 1; f < 6; ++f) t.write(sent[f]);
  collect(6);
  ASSERT_EQ(got.size(), 6u);
  for (FrameIndex f = 0; f < 6; ++f) EXPECT_EQ(got[f].header.frame, f);
  for (FrameIndex f = 1; f <= 3; ++f) {  // 4, 3, 2 newer scans waiting > max_backlog 1
    EXPECT_TRUE(got[f].skipped) << "frame " << f;
    EXPECT_EQ(got[f].num_scans, 0u) << "frame " << f;
    EXPECT_TRUE(got[f].xyz.empty()) << "frame " << f;
    EXPECT_EQ(got[f].current_scan_size, sent[f].scan.cloud.size()) << "frame " << f;
  }
  for (FrameIndex f = 4; f <= 5; ++f) {
    EXPECT_FALSE(got[f].skipped) << "frame " << f;
    EXPECT_EQ(got[f].num_scans, 4u) << "frame " << f << ": the skipped scans are past scans of its window";
    EXPECT_GT(got[f].past_source_index.size(), 0u) << "frame " << f << ": no past points sampled";
  }
  std::set<FrameIndex> marked;
  for (int i = 0; i < 40 && marked.size() < 3; ++i) {
    for (const auto& t : timings.take(64))
      if (t.stage == "volume_sampler.skipped") marked.insert(t.header.frame);
    if (marked.size() < 3) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(marked, (std::set<FrameIndex>{1, 2, 3}));
}

// A restarted sampler may be sent a scan before older ones (Cyclone hands a late-joining reader
// live samples and the transient_local history in either order; seen: 15, 18, 16, 17). A scan
// that skips ahead waits for the older ones (stage_services.frame_gap_timeout_ms, 500 ms
// shipped) and each gets its volume in order; one that comes after its window moved past it
// goes down the chain marked skipped instead of clearing the window.
TEST(SamplerFeedbackTest, AScanThatArrivesBeforeOlderOnesWaitsForThemAndALateOneGoesOnSkipped) {
  SamplerUnderTest t("sampler_order_test", {"--feedback-timeout-ms", "50"});
  ASSERT_TRUE(t.connected());
  alignment::Aligner aligner;
  std::vector<ScanAndPose> sent;
  for (FrameIndex f = 0; f < 6; ++f) {
    sent.push_back(scanAndPose(aligner, f, t.sensor));
    sent.back().scan.header.sensor_stamp_ns = 1'000'000'000 + static_cast<std::int64_t>(f) * 100'000'000;
    sent.back().pose.header.sensor_stamp_ns = sent.back().scan.header.sensor_stamp_ns;
  }
  std::vector<transport::Volume4D> got;
  auto collect = [&](std::size_t n) { t.collect(got, n); };
  t.write(sent[0]);
  t.write(sent[1]);
  collect(2);
  t.write(sent[3]);  // 2 is still to come
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  t.write(sent[2]);
  collect(4);
  ASSERT_EQ(got.size(), 4u);
  for (FrameIndex f = 0; f < 4; ++f) {
    EXPECT_EQ(got[f].header.frame, f);
    EXPECT_FALSE(got[f].skipped) << "frame " << f;
  }
  EXPECT_EQ(got[3].num_scans, 4u) << "frame 3's window lost the scans before it";

  // Frame 5 with 4 missing waits 500 ms, then goes; 4, arriving after that, is late.
  const auto t5 = Clock::now();
  t.write(sent[5]);
  collect(5);
  ASSERT_EQ(got.size(), 5u);
  const double waited_ms = std::chrono::duration<double, std::milli>(Clock::now() - t5).count();
  EXPECT_GE(waited_ms, 450.0) << "frame 5 did not wait for frame 4";
  EXPECT_EQ(got[4].header.frame, 5u);
  EXPECT_FALSE(got[4].skipped);
  t.write(sent[4]);
  collect(6);
  ASSERT_EQ(got.size(), 6u);
  EXPECT_EQ(got[5].header.frame, 4u);
  EXPECT_TRUE(got[5].skipped) << "a late scan was given a volume after a newer one";
  EXPECT_EQ(got[5].current_scan_size, sent[4].scan.cloud.size());
}

// The points and the pose of a scan come on two topics, in either order: a pose before its
// scan still gives the scan its volume. A pose that is no rigid motion loses its scan alone,
// named in the sampler's status; the next scan goes on (after the frame gap wait).
TEST(SamplerFeedbackTest, APoseBeforeItsScanIsJoinedAndABadPoseLosesOnlyItsScan) {
  SamplerUnderTest t("sampler_join_test", {"--feedback-timeout-ms", "50"});
  ASSERT_TRUE(t.connected());
  transport::Topic<transport::ServiceStatus> status_topic(t.participant, t.config.topic("status").name);
  transport::Reader<transport::ServiceStatus> statuses(status_topic, t.config.topicProfile("status"), "");
  alignment::Aligner aligner;
  std::vector<ScanAndPose> sent;
  for (FrameIndex f = 0; f < 3; ++f) sent.push_back(scanAndPose(aligner, f, t.sensor));
  std::vector<transport::Volume4D> got;
  auto collect = [&](std::size_t n) { t.collect(got, n); };
  t.poses.write(sent[0].pose);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  t.raw.write(sent[0].scan);
  collect(1);
  ASSERT_EQ(got.size(), 1u) << "a pose that came first was not joined with its scan";
  EXPECT_EQ(got[0].header.frame, 0u);
  EXPECT_EQ(got[0].current_scan_size, sent[0].scan.cloud.size());

  sent[1].pose.pose.matrix()(0, 1) = 0.5;  // sheared
  t.write(sent[1]);
  t.write(sent[2]);
  collect(2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].header.frame, 2u);
  EXPECT_FALSE(got[1].skipped);
  EXPECT_EQ(got[1].current_scan_size, sent[2].scan.cloud.size());
  std::string error;
  for (int i = 0; i < 250 && error.find("ScanPose.pose") == std::string::npos; ++i) {
    for (const auto& st : statuses.take(16))
      if (st.service == "volume_sampler" && st.header.sensor_id == t.sensor) error = st.last_error;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_NE(error.find("ScanPose.pose"), std::string::npos) << "last_error: " << error;
  EXPECT_NE(error.find("frame 1"), std::string::npos) << "last_error: " << error;
}

}  // namespace
}  // namespace pls4d
