#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "pls4d/core/atomic_file.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d {
namespace {

std::string readAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFileTest, WritesAndReplacesCreatingTheFolder) {
  testing::TempDir dir;
  const auto p = dir.path() / "a" / "b" / "report.json";
  writeFileAtomically(p, "first");
  EXPECT_EQ(readAll(p), "first");
  writeFileAtomically(p, "second, longer");
  EXPECT_EQ(readAll(p), "second, longer");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(p.parent_path())) ++files;
  EXPECT_EQ(files, 1u) << "no temporary file is left behind";
}

TEST(AtomicFileTest, AFolderThatCannotBeCreatedIsAnErrorNamingIt) {
  testing::TempDir dir;
  const auto blocker = dir.path() / "file";
  std::ofstream(blocker) << "x";
  try {
    writeFileAtomically(blocker / "sub" / "r.json", "x");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find((blocker / "sub").string()), std::string::npos) << e.what();
  }
}

TEST(AtomicFileTest, AFullDiskLeavesTheOldFileWhole) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  testing::TempDir dir;
  // /dev/full accepts the open and fails every write with ENOSPC: the rename never happens,
  // so a symlink to it stands for a full disk without filling one.
  const auto p = dir.path() / "metrics.json";
  writeFileAtomically(p, "old");
  const std::filesystem::path tmp = p.string() + ".tmp" + std::to_string(::getpid());
  std::filesystem::create_symlink("/dev/full", tmp);
  try {
    writeFileAtomically(p, std::string(1 << 20, 'x'));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find("metrics.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readAll(p), "old");
}

}  // namespace
}  // namespace pls4d
