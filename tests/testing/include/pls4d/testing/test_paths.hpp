#pragma once
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace pls4d::testing {

// ../shared/data beside the project root, or nullopt when absent (a user's clone).
std::optional<std::filesystem::path> sharedDataDir();
// ../shared/data/semantickitti-mini, or nullopt.
std::optional<std::filesystem::path> realMiniDataset();
// What a real-data test does when it starts: run on the data, skip (a user's clone has no
// ../shared), or fail (CI must never pass by skipping every real-data test).
enum class RealDataAction { kRun, kSkip, kFail };
// `ci_env` is the value of $CI (nullptr when unset); CI sets CI=true.
RealDataAction realDataAction(bool data_present, const char* ci_env);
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

// Skips the current test with a message when the real SemanticKITTI frames are absent, or fails
// it when CI=true (realDataAction).
#define PLS4D_REQUIRE_REAL_DATA(var)                                                                       \
  const auto var##_opt = ::pls4d::testing::realMiniDataset();                                             \
  switch (::pls4d::testing::realDataAction(var##_opt.has_value(), std::getenv("CI"))) {                   \
    case ::pls4d::testing::RealDataAction::kFail:                                                         \
      GTEST_FAIL() << "CI=true but ../shared/data/semantickitti-mini is missing: real-data tests must run in CI"; \
    case ::pls4d::testing::RealDataAction::kSkip:                                                         \
      GTEST_SKIP() << "../shared/data/semantickitti-mini not found: real-data test skipped";              \
    case ::pls4d::testing::RealDataAction::kRun:                                                          \
      break;                                                                                              \
  }                                                                                                       \
  const std::filesystem::path var = *var##_opt
