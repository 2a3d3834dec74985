#include "pls4d/service/frame_log.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::service {
namespace {

TEST(FrameLogTest, AFrameIsItsSequenceNumberAndStamp) {
  FrameLog log;
  log.markDone({"00", 3, 100});
  EXPECT_TRUE(log.done({"00", 3, 100}));
  EXPECT_FALSE(log.done({"00", 3, 101}));  // a new replay of frame 3
  EXPECT_FALSE(log.done({"01", 3, 100}));
  EXPECT_FALSE(log.done({"00", 4, 100}));
  EXPECT_EQ(log.last()->frame, 3u);
}

TEST(FrameLogTest, SurvivesTheProcessWithTheServiceStateAndForgetsTheOldest) {
  testing::TempDir dir;
  const std::string file = stateFile(dir.path().string(), "tracker", "lidar");
  EXPECT_EQ(std::filesystem::path(file).filename(), "tracker-lidar.state");
  {
    FrameLog log(file);
    EXPECT_FALSE(log.restored());
    for (FrameIndex f = 0; f < FrameLog::kKept + 10; ++f) log.markDone({"07", f, 1000 + f}, "state " + std::to_string(f));
  }
  const FrameLog back(file);
  EXPECT_TRUE(back.restored());
  EXPECT_EQ(back.size(), FrameLog::kKept);
  EXPECT_FALSE(back.done({"07", 9, 1009}));
  EXPECT_TRUE(back.done({"07", 10, 1010}));
  EXPECT_EQ(back.last()->frame, FrameLog::kKept + 9);
  EXPECT_EQ(back.state(), "state " + std::to_string(FrameLog::kKept + 9));
  EXPECT_TRUE(stateFile("", "tracker", "lidar").empty());
}

TEST(FrameLogTest, AFileThatIsNotALogIsAFormatErrorNamingIt) {
  testing::TempDir dir;
  const auto file = dir.path() / "x.state";
  std::ofstream(file) << "hello";
  try {
    FrameLog log(file.string());
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_EQ(e.where(), file.string());
  }
  FrameLog good((dir.path() / "good.state").string());
  good.markDone({"00", 1, 2}, "abc");
  std::ifstream in(dir.path() / "good.state", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t n = 9; n < bytes.size(); ++n) {  // every truncation past the magic
    std::ofstream(file, std::ios::binary) << bytes.substr(0, n);
    EXPECT_THROW(FrameLog(file.string()), Error) << n;
  }
}

TEST(FrameLogTest, AFailedWriteLeavesTheLogAsItWas) {
  FrameLog log("/dev/full/no/such/dir/x.state");
  EXPECT_THROW(log.markDone({"00", 1, 2}), Error);
  EXPECT_FALSE(log.done({"00", 1, 2}));
}

}  // namespace
}  // namespace pls4d::service
