#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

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

// scan_ingest -> ego_align on real sequence 00 (2 MB scans): this process reads the points and
// the poses as the sampler does, and moves each scan by its pose.
void expectSequenceArrivesAligned(const std::filesystem::path& root) {
  const auto dir = root / "sequences" / "00";
  const auto sequence = kitti::Sequence::open(dir);
  transport::prepareTransport();  // CYCLONEDDS_URI for the children too
  const std::string sensor = "ingest_align_test_" + std::to_string(getpid());  // own partition
  const auto bin = testing::binaryDir() / "services";

  transport::Participant participant(kTestDomain);
  const auto config = transport::loadDefaultTransportConfig();
  transport::Topic<transport::RawScan> raw_topic(participant, config.topic("raw_scan").name);
  transport::Reader<transport::RawScan> raw(raw_topic, config.topicProfile("raw_scan"), sensor);
  transport::Topic<transport::ScanPose> pose_topic(participant, config.topic("scan_pose").name);
  transport::Reader<transport::ScanPose> poses(pose_topic, config.topicProfile("scan_pose"), sensor);

  const std::vector<std::string> common = {"--domain", std::to_string(kTestDomain), "--sensor", sensor,
                                           "--log-level", "warn"};
  // This process stands for the sampler; public_output is not expected.
  testing::TempDir tmp("pls4d-ingest-align");
  const auto no_public = tmp.path() / "public_output.yaml";
  std::ofstream(no_public) << "public_output:\n  enabled: false\n  frame_id: velodyne\n  join_buffer_frames: 32\n"
                              "  velocity_max_gap_frames: 2\n  scan_period_s: 0.1037\n";
  std::vector<std::string> align_args = {(bin / "ego_align" / "ego_align").string(), dir.string(),
                                         "--public-output-config", no_public.string()};
  align_args.insert(align_args.end(), common.begin(), common.end());
  Child align(align_args);
  ASSERT_TRUE(align.started());
  ASSERT_TRUE(poses.waitForWriters(1, std::chrono::seconds(20)));
  std::vector<std::string> ingest_args = {(bin / "scan_ingest" / "scan_ingest").string(), dir.string(), "--rate",
                                          "0", "--ground-truth-readers", "0", "--public-output-config",
                                          no_public.string()};
  ingest_args.insert(ingest_args.end(), common.begin(), common.end());
  Child ingest(ingest_args);
  ASSERT_TRUE(ingest.started());

  transport::WaitSet ws(participant);
  ws.attach(raw);
  ws.attach(poses);
  std::vector<transport::RawScan> scans;
  std::vector<transport::ScanPose> got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while ((scans.size() < sequence.size() || got.size() < sequence.size()) &&
         std::chrono::steady_clock::now() < deadline) {
    ws.wait(std::chrono::milliseconds(200));
    for (auto& m : raw.take()) scans.push_back(std::move(m));
    for (auto& m : poses.take()) got.push_back(std::move(m));
  }
  EXPECT_EQ(ingest.wait(), 0);
  ASSERT_EQ(scans.size(), sequence.size());
  ASSERT_EQ(got.size(), sequence.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& m = got[i];
    EXPECT_EQ(m.header.frame, i);
    EXPECT_EQ(m.header.sequence, sequence.id());
    EXPECT_EQ(scans[i].header.frame, i);
    EXPECT_EQ(scans[i].cloud.size(), sequence.scan(i).size());
    EXPECT_TRUE(m.pose.isApprox(sequence.pose(i), 1e-9)) << "frame " << i;
    ASSERT_EQ(m.header.trace.size(), 2u);
    EXPECT_EQ(m.header.trace[0].stage, "scan_ingest");
    EXPECT_EQ(m.header.trace[1].stage, "ego_align");
  }
  // Origin-relative world coordinates: the origin is the first pose's translation, and each
  // point is its sensor-frame point moved by the pose.
  EXPECT_LT((got.front().origin - got.front().pose.translation()).norm(), 1e-9);
  for (std::size_t i : {std::size_t{0}, got.size() - 1}) {
    const auto aligned = service::toAlignedScan(scans[i], got[i]);
    const auto raw_scan = sequence.scan(i);
    const Eigen::Vector3d expected = got[i].pose * raw_scan.xyz(0).cast<double>() - got[i].origin;
    EXPECT_LT((aligned.world_points.xyz(0).cast<double>() - expected).norm(), 1e-3) << "frame " << i;
  }
}

TEST(IngestAlignTest, RealSequenceArrivesAlignedFrameByFrame) {
  PLS4D_REQUIRE_REAL_DATA(root);
  expectSequenceArrivesAligned(root);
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
  expectSequenceArrivesAligned(root);
}

}  // namespace
}  // namespace pls4d
