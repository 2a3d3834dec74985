#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/kitti/sequence.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "synthetic_sequence.hpp"

namespace pls4d::kitti {
namespace {
namespace fs = std::filesystem;
using pls4d::testing::TempDir;

TEST(DatasetTest, ListsSequenceFoldersSorted) {
  TempDir tmp;
  testing::writeSyntheticSequence(tmp.path() / "sequences" / "08", 2, 41);
  testing::writeSyntheticSequence(tmp.path() / "sequences" / "02", 3, 42);
  std::ofstream(tmp.path() / "sequences" / "README") << "not a sequence";
  const Dataset data(tmp.path());
  EXPECT_EQ(data.sequenceIds(), (std::vector<SequenceId>{"02", "08"}));
  EXPECT_EQ(data.sequence("02").size(), 3u);
}

TEST(DatasetTest, RejectsRootWithoutSequencesFolder) {
  TempDir tmp;
  try {
    Dataset data(tmp.path());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_EQ(e.where(), tmp.path().string());
    EXPECT_NE(e.message().find("sequences"), std::string::npos) << e.what();
  }
}

TEST(DatasetTest, RejectsUnknownSequence) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "sequences");
  const Dataset data(tmp.path());
  EXPECT_TRUE(data.sequenceIds().empty());
  EXPECT_THROW(data.sequence("03"), Error);
}

TEST(PredictionTest, WritesWhereTheOfficialToolsReadAndRoundTrips) {
  TempDir tmp;
  std::mt19937 rng(43);
  std::vector<std::uint32_t> labels(1234);
  for (auto& l : labels) l = rng();
  writePrediction(tmp.path(), "08", 17, labels);
  EXPECT_TRUE(fs::is_regular_file(tmp.path() / "sequences" / "08" / "predictions" / "000017.label"));
  EXPECT_EQ(predictionPath(tmp.path(), "08", 17), tmp.path() / "sequences" / "08" / "predictions" / "000017.label");
  EXPECT_EQ(readPrediction(tmp.path(), "08", 17, labels.size()), labels);
  EXPECT_THROW(readPrediction(tmp.path(), "08", 17, labels.size() - 1), Error);
  EXPECT_THROW(readPrediction(tmp.path(), "08", 18, labels.size()), Error);
}

}  // namespace
}  // namespace pls4d::kitti
