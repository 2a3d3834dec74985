#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/ids.hpp"
#include "pls4d/kitti/files.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::kitti {
namespace {

std::vector<std::uint32_t> randomLabels(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::uint32_t> sem(0, 259), inst(0, 65535);
  std::vector<std::uint32_t> labels(n);
  for (auto& l : labels) l = encodeLabel(sem(rng), inst(rng));
  return labels;
}

TEST(LabelFileTest, RoundTripsBitExactWithSemanticInLowBits) {
  testing::TempDir dir;
  const auto labels = randomLabels(5000, 7);
  writeLabels(dir.path() / "labels" / "000000.label", labels);
  const auto back = readLabels(dir.path() / "labels" / "000000.label", labels.size());
  EXPECT_EQ(back, labels);
  // The file layout is the plain little-endian uint32 array the dev kit reads.
  std::ifstream in(dir.path() / "labels" / "000000.label", std::ios::binary);
  std::uint32_t first = 0;
  in.read(reinterpret_cast<char*>(&first), 4);
  EXPECT_EQ(semanticOf(first), labels[0] & 0xFFFFu);
  EXPECT_EQ(instanceOf(first), labels[0] >> 16);
}

TEST(LabelFileTest, RejectsCountDifferentFromPointCount) {
  testing::TempDir dir;
  const auto file = dir.path() / "000000.label";
  writeLabels(file, randomLabels(100, 8));
  try {
    readLabels(file, 101);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_EQ(e.where(), file.string());
    EXPECT_NE(e.message().find("100"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("101"), std::string::npos) << e.what();
  }
}

TEST(LabelFileTest, RejectsSizeNotMultipleOf4) {
  testing::TempDir dir;
  const auto file = dir.path() / "000000.label";
  std::ofstream(file, std::ios::binary) << "abcdefg";
  try {
    readLabels(file);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
    EXPECT_EQ(e.where(), file.string());
  }
}

TEST(LabelFileTest, RejectsEmptyAndMissingFiles) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "empty.label", std::ios::binary).flush();
  EXPECT_THROW(readLabels(dir.path() / "empty.label"), Error);
  try {
    readLabels(dir.path() / "missing.label");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_EQ(e.where(), (dir.path() / "missing.label").string());
  }
}

}  // namespace
}  // namespace pls4d::kitti
