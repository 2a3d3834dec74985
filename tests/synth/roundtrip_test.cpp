#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/files.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/synth/generator.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::synth {
namespace {

SynthOptions smallOptions(std::uint64_t seed) {
  SynthOptions o = loadDefaultSynthOptions();
  o.seed = seed;
  o.frames = 5;
  o.sensor.azimuth_steps = 300;
  return o;
}

TEST(SynthRoundTripTest, KittiReadersReturnExactlyWhatWasWritten) {
  testing::TempDir tmp("synth-roundtrip");
  const auto seq = generateSequence(smallOptions(3), "04");
  writeSequence(tmp.path(), seq);
  const auto dir = tmp.path() / "sequences" / "04";
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    const auto name = kitti::frameName(static_cast<std::uint32_t>(i));
    EXPECT_TRUE(kitti::readScan(dir / "velodyne" / (name + ".bin")) == seq.frames[i].cloud);
    EXPECT_EQ(kitti::readLabels(dir / "labels" / (name + ".label")), seq.frames[i].labels);
  }
  const auto calib = kitti::readCalib(dir / "calib.txt");
  EXPECT_TRUE(calib.velo_to_cam.isApprox(seq.calibration.velo_to_cam, 1e-12));
  const auto camera = kitti::readPoses(dir / "poses.txt");
  ASSERT_EQ(camera.size(), seq.frames.size());
  for (std::size_t i = 0; i < camera.size(); ++i) {
    // poses.txt holds camera-0 poses: P_i = Tr L_i inv(Tr).
    const Pose expected = calib.velo_to_cam * seq.frames[i].pose * calib.velo_to_cam.inverse();
    EXPECT_LT((camera[i].matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-6) << "frame " << i;
  }
  const auto times = kitti::readTimes(dir / "times.txt");
  ASSERT_EQ(times.size(), seq.frames.size());
  for (std::size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], seq.frames[i].stamp, 1e-6);
}

TEST(SynthRoundTripTest, AWrittenDatasetLoadsThroughDatasetAndSequence) {
  testing::TempDir tmp("synth-dataset");
  const auto opts = smallOptions(10);
  const auto summary = writeDataset(tmp.path(), opts, 2);
  EXPECT_EQ(summary.sequences, 2u);
  EXPECT_EQ(summary.frames, 2u * static_cast<std::size_t>(opts.frames));

  kitti::Dataset dataset(tmp.path());
  ASSERT_EQ(dataset.sequenceIds(), (std::vector<SequenceId>{"00", "01"}));
  for (int s = 0; s < 2; ++s) {
    SynthOptions o = opts;
    o.seed = opts.seed + static_cast<std::uint64_t>(s);  // sequence i uses seed + i
    const auto expected = generateSequence(o, dataset.sequenceIds()[static_cast<std::size_t>(s)]);
    const auto seq = dataset.sequence(expected.id);
    ASSERT_EQ(seq.size(), expected.frames.size());
    EXPECT_TRUE(seq.hasLabels());
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const auto f = seq.frame(i);
      EXPECT_TRUE(f.cloud == expected.frames[i].cloud);
      EXPECT_EQ(f.labels, expected.frames[i].labels);
      // Sequence::pose = inv(Tr) P_i Tr must give back the LiDAR pose.
      EXPECT_LT((f.pose.matrix() - expected.frames[i].pose.matrix()).cwiseAbs().maxCoeff(), 1e-5) << "frame " << i;
    }
  }
}

TEST(SynthRoundTripTest, WriteDatasetRejectsABadSequenceCount) {
  testing::TempDir tmp("synth-bad");
  EXPECT_THROW(writeDataset(tmp.path(), smallOptions(1), 0), Error);
}

}  // namespace
}  // namespace pls4d::synth
