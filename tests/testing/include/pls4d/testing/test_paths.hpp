#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace pls4d::testing {

// ../shared/data beside the project root, or nullopt when absent (a user's clone).
std::optional<std::filesystem::path> sharedDataDir();
// ../shared/data/semantickitti-mini, or nullopt.
std::optional<std::filesystem::path> realMiniDataset();
// The build folder (for binaries under test).
std::filesystem::path binaryDir();

// A fresh folder removed when the object dies.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "pls4d-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace pls4d::testing

// Skips the current test with a message when the real SemanticKITTI frames are absent.
#define PLS4D_REQUIRE_REAL_DATA(var)                                                         \
  const auto var##_opt = ::pls4d::testing::realMiniDataset();                               \
  if (!var##_opt) GTEST_SKIP() << "../shared/data/semantickitti-mini not found: real-data test skipped"; \
  const std::filesystem::path var = *var##_opt
