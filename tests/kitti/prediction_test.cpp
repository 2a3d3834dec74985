// Prediction files: written whole or not at all, and never mixed with an earlier run's.
#include <unistd.h>

#include <fstream>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::kitti {
namespace {
namespace fs = std::filesystem;

TEST(PredictionTest, AFullDiskLeavesTheEarlierPredictionWhole) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  pls4d::testing::TempDir dir;
  const std::vector<std::uint32_t> old_labels(1000, 40), new_labels(300000, 10);
  writePrediction(dir.path(), "00", 3, old_labels);
  // The write goes through PATH.tmp<pid>; /dev/full there fails it as a full disk would.
  const fs::path path = predictionPath(dir.path(), "00", 3);
  fs::create_symlink("/dev/full", path.string() + ".tmp" + std::to_string(::getpid()));
  EXPECT_THROW(writePrediction(dir.path(), "00", 3, new_labels), Error);
  EXPECT_EQ(readPrediction(dir.path(), "00", 3, old_labels.size()), old_labels);
}

TEST(PredictionTest, AMissingOrEmptyRootIsReady) {
  pls4d::testing::TempDir dir;
  EXPECT_NO_THROW(preparePredictionRoot(dir.path() / "new", false));
  EXPECT_NO_THROW(preparePredictionRoot(dir.path(), false));
}

TEST(PredictionTest, AnEarlierRunsOutputIsRefusedWithoutOverwrite) {
  pls4d::testing::TempDir dir;
  writePrediction(dir.path(), "00", 0, {40, 40});
  std::ofstream(dir.path() / "metrics.json") << "{}";
  try {
    preparePredictionRoot(dir.path(), false);
    FAIL() << "a non-empty output folder was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), dir.path().string());
    EXPECT_NE(std::string(e.what()).find("--overwrite"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(dir.path() / "metrics.json"));
  preparePredictionRoot(dir.path(), true);
  EXPECT_FALSE(fs::exists(dir.path() / "metrics.json"));
  EXPECT_FALSE(fs::exists(predictionPath(dir.path(), "00", 0)));
}

TEST(PredictionTest, OverwriteNeverDeletesWhatIsNotARunsOutput) {
  pls4d::testing::TempDir dir;
  writePrediction(dir.path(), "00", 0, {40, 40});
  std::ofstream(dir.path() / "thesis.tex") << "months of work";
  EXPECT_THROW(preparePredictionRoot(dir.path(), true), Error);
  EXPECT_TRUE(fs::exists(dir.path() / "thesis.tex"));
  EXPECT_TRUE(fs::exists(predictionPath(dir.path(), "00", 0)));
}

}  // namespace
}  // namespace pls4d::kitti
