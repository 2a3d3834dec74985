#include "pls4d/interop/mcap_writer.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::interop {
namespace {

const std::string kMagic("\x89MCAP0\r\n", 8);

std::string readAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <typename T>
T at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

// The opcodes of the records between the two magics, walking the record lengths (not the
// chunks' insides): a check of the framing that needs no MCAP library.
std::vector<int> topLevelOpcodes(const std::string& file) {
  std::vector<int> ops;
  EXPECT_GE(file.size(), 2 * kMagic.size());
  EXPECT_EQ(file.substr(0, 8), kMagic);
  EXPECT_EQ(file.substr(file.size() - 8), kMagic);
  std::size_t pos = 8;
  while (pos + 9 <= file.size() - 8) {
    ops.push_back(static_cast<std::uint8_t>(file[pos]));
    pos += 9 + at<std::uint64_t>(file, pos + 1);
  }
  EXPECT_EQ(pos, file.size() - 8) << "the last record must end at the closing magic";
  return ops;
}

TEST(McapWriterTest, WritesAPartialFileAndRenamesItOnClose) {
  testing::TempDir dir;
  const auto path = dir.path() / "rec.mcap";
  const auto partial = dir.path() / "rec.mcap.partial";
  McapWriter w(path);
  const auto schema = w.addSchema("pkg/msg/T", "ros2msg", "uint8 x\n");
  const auto channel = w.addChannel(schema, "/t", "cdr");
  w.write(channel, 0, 10, 10, std::vector<std::uint8_t>{0, 1, 0, 0, 7});
  EXPECT_TRUE(std::filesystem::exists(partial));
  EXPECT_FALSE(std::filesystem::exists(path)) << "an unfinished recording must not carry the final name";
  w.close();
  EXPECT_FALSE(std::filesystem::exists(partial));
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(w.isOpen());
  w.close();  // idempotent
  EXPECT_EQ(w.messageCount(), 1u);
}

TEST(McapWriterTest, HasHeaderChunkIndexesSummaryAndFooterInOrder) {
  testing::TempDir dir;
  const auto path = dir.path() / "rec.mcap";
  {
    McapWriter w(path);
    const auto s = w.addSchema("pkg/msg/T", "ros2msg", "uint8 x\n");
    const auto a = w.addChannel(s, "/a", "cdr");
    const auto b = w.addChannel(s, "/b", "cdr");
    w.write(a, 0, 10, 10, std::vector<std::uint8_t>{0, 1, 0, 0, 1});
    w.write(b, 0, 20, 20, std::vector<std::uint8_t>{0, 1, 0, 0, 2});
    w.close();
  }
  const std::string file = readAll(path);
  // Header, Chunk, 2 Message Index, Data End, 1 Schema, 2 Channel, Statistics, Chunk Index,
  // 4 Summary Offset, Footer.
  const std::vector<int> expected{0x01, 0x06, 0x07, 0x07, 0x0F, 0x03, 0x04, 0x04,
                                  0x0B, 0x08, 0x0E, 0x0E, 0x0E, 0x0E, 0x02};
  EXPECT_EQ(topLevelOpcodes(file), expected);
  // Footer: summary_start points at the first Schema, right after Data End (13 bytes).
  const std::size_t footer = file.size() - 8 - 29;
  ASSERT_EQ(static_cast<std::uint8_t>(file[footer]), 0x02);
  const auto summary_start = at<std::uint64_t>(file, footer + 9);
  EXPECT_EQ(static_cast<std::uint8_t>(file[summary_start]), 0x03);
  EXPECT_EQ(static_cast<std::uint8_t>(file[summary_start - 13]), 0x0F);
  EXPECT_NE(at<std::uint32_t>(file, footer + 25), 0u) << "summary CRC computed";
  EXPECT_NE(at<std::uint32_t>(file, summary_start - 4), 0u) << "data section CRC computed";
}

TEST(McapWriterTest, SmallChunkSizeGivesAChunkPerMessage) {
  testing::TempDir dir;
  const auto path = dir.path() / "rec.mcap";
  McapWriter::Options options;
  options.chunk_size = 1;
  McapWriter w(path, options);
  const auto c = w.addChannel(0, "/raw", "application/octet-stream");
  for (std::uint32_t i = 0; i < 3; ++i) w.write(c, i, 100 + i, 100 + i, std::vector<std::uint8_t>(10, 1));
  w.close();
  int chunks = 0;
  for (int op : topLevelOpcodes(readAll(path))) chunks += op == 0x06;
  EXPECT_EQ(chunks, 3);
}

TEST(McapWriterTest, UnknownIdsAndUseAfterCloseAreInvalidArguments) {
  testing::TempDir dir;
  McapWriter w(dir.path() / "rec.mcap");
  const auto expectInvalid = [](const auto& call) {
    try {
      call();
      ADD_FAILURE() << "expected kInvalidArgument";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << e.what();
      EXPECT_NE(std::string(e.what()).find("rec.mcap"), std::string::npos) << e.what();
    }
  };
  expectInvalid([&] { w.addChannel(3, "/t", "cdr"); });
  expectInvalid([&] { w.write(1, 0, 0, 0, std::vector<std::uint8_t>{}); });
  w.close();
  expectInvalid([&] { w.addSchema("a", "b", "c"); });
  expectInvalid([&] { w.write(1, 0, 0, 0, std::vector<std::uint8_t>{}); });
}

TEST(McapWriterTest, AFolderThatCannotBeCreatedIsAnIoErrorNamingTheFile) {
  testing::TempDir dir;
  const auto blocker = dir.path() / "file";
  std::ofstream(blocker) << "x";
  try {
    McapWriter w(blocker / "sub" / "rec.mcap");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find((blocker / "sub" / "rec.mcap").string()), std::string::npos) << e.what();
  }
}

TEST(McapWriterTest, AFullDiskIsAnIoErrorAndLeavesNoCompleteFile) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  testing::TempDir dir;
  const auto path = dir.path() / "rec.mcap";
  // /dev/full takes the open and fails writes with ENOSPC, as a full disk would.
  std::filesystem::create_symlink("/dev/full", dir.path() / "rec.mcap.partial");
  try {
    McapWriter w(path);
    const auto c = w.addChannel(0, "/raw", "application/octet-stream");
    w.write(c, 0, 1, 1, std::vector<std::uint8_t>(1 << 20, 1));
    w.close();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(McapWriterTest, AWriterDestroyedWithoutCloseLeavesOnlyThePartialFile) {
  testing::TempDir dir;
  const auto path = dir.path() / "rec.mcap";
  {
    McapWriter w(path);
    const auto s = w.addSchema("pkg/msg/T", "ros2msg", "uint8 x\n");
    w.write(w.addChannel(s, "/a", "cdr"), 0, 10, 10, std::vector<std::uint8_t>{0, 1, 0, 0, 1});
  }  // as when an exception unwinds a run: the recording may be incomplete
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "rec.mcap.partial"));
}

}  // namespace
}  // namespace pls4d::interop
