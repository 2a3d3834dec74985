#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <optional>

#include <gtest/gtest.h>

#include "pls4d/core/paths.hpp"

#include "pls4d/kitti/sequence.hpp"
#include "pls4d/service/stage_messages.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "pls4d/transport/environment.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/waitset.hpp"

extern char** environ;

namespace pls4d {
namespace {

constexpr std::uint32_t kTestDomain = 17;

// A child process killed (SIGTERM) and reaped when the object dies.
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
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
};

// scan_ingest -> ego_align on real sequences (2 MB scans), replayed one after another: this
// process reads the points and the poses as the sampler does, and moves each scan by its pose.
// ego_align is given the poses of `aligned` alone; the scans of the other replayed sequences
// must be dropped as bad input (its status says so) while it goes on.
void expectSequencesArriveAligned(const std::filesystem::path& root, const std::vector<std::string>& replayed = {"00"},
                                  std::vector<std::string> aligned = {}) {
  if (aligned.empty()) aligned = replayed;
  std::vector<kitti::Sequence> sequences;  // those that get poses, in replay order
  std::vector<std::string> ingest_dirs, align_dirs;
  std::size_t expected_scans = 0;
  for (const auto& id : replayed) {
    const auto dir = root / "sequences" / id;
    ingest_dirs.push_back(dir.string());
    const auto sequence = kitti::Sequence::open(dir);
    expected_scans += sequence.size();
    if (std::find(aligned.begin(), aligned.end(), id) != aligned.end()) {
      align_dirs.push_back(dir.string());
      sequences.push_back(sequence);
    }
  }
  std::size_t expected_poses = 0;
  for (const auto& q : sequences) expected_poses += q.size();
  transport::prepareTransport();  // CYCLONEDDS_URI for the children too
  const std::string sensor = "ingest_align_test_" + std::to_string(getpid());  // own partition
  const auto bin = testing::binaryDir() / "services";

  transport::Participant participant(kTestDomain);
  const auto config = transport::loadDefaultTransportConfig();
  transport::Topic<transport::RawScan> raw_topic(participant, config.topic("raw_scan").name);
  transport::Reader<transport::RawScan> raw(raw_topic, config.topicProfile("raw_scan"), sensor);
  transport::Topic<transport::ScanPose> pose_topic(participant, config.topic("scan_pose").name);
  transport::Reader<transport::ScanPose> poses(pose_topic, config.topicProfile("scan_pose"), sensor);
  transport::Topic<transport::ServiceStatus> status_topic(participant, config.topic("status").name);
  transport::Reader<transport::ServiceStatus> statuses(status_topic, config.topicProfile("status"),
                                                       config.topic("status").partitioned ? sensor : "");

  const std::vector<std::string> common = {"--domain", std::to_string(kTestDomain), "--sensor", sensor,
                                           "--log-level", "warn"};
  // This process stands for the sampler; public_output is not expected.
  testing::TempDir tmp("pls4d-ingest-align");
  const auto no_public = tmp.path() / "public_output.yaml";
  std::ofstream(no_public) << "public_output:\n  enabled: false\n  frame_id: velodyne\n  join_buffer_frames: 32\n"
                              "  velocity_max_gap_frames: 2\n  scan_period_s: 0.1037\n";
  std::vector<std::string> align_args = {(bin / "ego_align" / "ego_align").string()};
  align_args.insert(align_args.end(), align_dirs.begin(), align_dirs.end());
  align_args.insert(align_args.end(), {"--public-output-config", no_public.string()});
  align_args.insert(align_args.end(), common.begin(), common.end());
  Child align(align_args);
  ASSERT_TRUE(align.started());
  ASSERT_TRUE(poses.waitForWriters(1, std::chrono::seconds(20)));
  std::vector<std::string> ingest_args = {(bin / "scan_ingest" / "scan_ingest").string()};
  ingest_args.insert(ingest_args.end(), ingest_dirs.begin(), ingest_dirs.end());
  ingest_args.insert(ingest_args.end(),
                     {"--rate", "0", "--ground-truth-readers", "0", "--public-output-config", no_public.string()});
  ingest_args.insert(ingest_args.end(), common.begin(), common.end());
  Child ingest(ingest_args);
  ASSERT_TRUE(ingest.started());

  transport::WaitSet ws(participant);
  ws.attach(raw);
  ws.attach(poses);
  std::vector<transport::RawScan> scans;
  std::vector<transport::ScanPose> got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::optional<transport::ServiceStatus> align_status;  // the newest with every dropped scan
  const std::size_t expected_dropped = expected_scans - expected_poses;
  while ((scans.size() < expected_scans || got.size() < expected_poses ||
          (expected_dropped > 0 && (!align_status || align_status->frames_dropped < expected_dropped))) &&
         std::chrono::steady_clock::now() < deadline) {
    ws.wait(std::chrono::milliseconds(200));
    for (auto& m : raw.take()) scans.push_back(std::move(m));
    for (auto& m : poses.take()) got.push_back(std::move(m));
    for (auto& m : statuses.take())
      if (m.service == "ego_align" && m.header.sensor_id == sensor) align_status = std::move(m);
  }
  EXPECT_EQ(ingest.wait(), 0);
  ASSERT_EQ(scans.size(), expected_scans);
  ASSERT_EQ(got.size(), expected_poses);
  std::size_t i = 0;
  for (const auto& sequence : sequences) {
    std::size_t scan_at = 0;  // the raw scans of this sequence's frames
    while (scan_at < scans.size() && scans[scan_at].header.sequence != sequence.id()) ++scan_at;
    for (std::size_t f = 0; f < sequence.size(); ++f, ++i) {
      const auto& m = got[i];
      EXPECT_EQ(m.header.frame, f);
      EXPECT_EQ(m.header.sequence, sequence.id());
      const auto& scan = scans[scan_at + f];
      EXPECT_EQ(scan.header.sequence, sequence.id());
      EXPECT_EQ(scan.header.frame, f);
      EXPECT_EQ(scan.cloud.size(), sequence.scan(f).size());
      EXPECT_TRUE(m.pose.isApprox(sequence.pose(f), 1e-9)) << "sequence " << sequence.id() << " frame " << f;
      ASSERT_EQ(m.header.trace.size(), 2u);
      EXPECT_EQ(m.header.trace[0].stage, "scan_ingest");
      EXPECT_EQ(m.header.trace[1].stage, "ego_align");
      // Origin-relative world coordinates: each sequence's origin is its first pose's
      // translation, and each point is its sensor-frame point moved by the pose.
      if (f == 0) {
        EXPECT_LT((m.origin - m.pose.translation()).norm(), 1e-9) << "sequence " << sequence.id();
      }
      if (f == 0 || f + 1 == sequence.size()) {
        const auto moved = service::toAlignedScan(scan, m);
        const Eigen::Vector3d expected = m.pose * sequence.scan(f).xyz(0).cast<double>() - m.origin;
        EXPECT_LT((moved.world_points.xyz(0).cast<double>() - expected).norm(), 1e-3) << "frame " << f;
      }
    }
  }
  if (expected_dropped > 0) {
    ASSERT_TRUE(align_status.has_value());
    EXPECT_EQ(align_status->frames_dropped, expected_dropped);
    EXPECT_NE(align_status->last_error.find("header.sequence"), std::string::npos) << align_status->last_error;
    EXPECT_NE(align_status->last_error.find("not one ego_align has poses for"), std::string::npos)
        << align_status->last_error;
  }
}

TEST(IngestAlignTest, RealSequenceArrivesAlignedFrameByFrame) {
  PLS4D_REQUIRE_REAL_DATA(root);
  expectSequencesArriveAligned(root);
}

// A replay of two sequences is one stream: each scan is moved by its own sequence's poses, and
// the second sequence starts a new origin.
TEST(IngestAlignTest, TwoSequencesArriveOneAfterTheOtherEachMovedByItsOwnPoses) {
  PLS4D_REQUIRE_REAL_DATA(root);
  expectSequencesArriveAligned(root, {"00", "07"});
}

// Bad input: scans of a sequence ego_align has no poses for are dropped, each named, and the
// ones it has poses for still get them.
TEST(IngestAlignTest, ScansOfASequenceWithoutPosesAreDroppedAndTheRestAligned) {
  PLS4D_REQUIRE_REAL_DATA(root);
  expectSequencesArriveAligned(root, {"07", "00"}, {"00"});
}

// A stock kernel caps socket buffers at 208 KB (net.core.rmem_max = 212992), far below the
// 4 MB the shipped config asks for. The same config with its buffers capped there (max = 192 KiB,
// for this test's processes only) must still start and deliver every 2 MB scan.
TEST(IngestAlignTest, EveryScanArrivesWithSocketBuffersCappedBelowFourMegabytes) {
  PLS4D_REQUIRE_REAL_DATA(root);
  std::ifstream in(configPath("cyclonedds.xml"));
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t replaced = 0;
  for (std::size_t at; (at = xml.find("max=\"4MB\"")) != std::string::npos; ++replaced) xml.replace(at, 9, "max=\"192KiB\"");
  ASSERT_EQ(replaced, 2u) << "the shipped config should ask for 4 MB receive and send buffers";
  testing::TempDir dir;
  const auto capped = dir.path() / "cyclonedds-capped.xml";
  std::ofstream(capped) << xml;
  ASSERT_EQ(transport::configuredBufferSize(capped.string(), "SocketReceiveBufferSize", "max"), 192u << 10);
  setenv("CYCLONEDDS_URI", ("file://" + capped.string()).c_str(), 1);  // this process and its children
  expectSequencesArriveAligned(root);
}

}  // namespace
}  // namespace pls4d
