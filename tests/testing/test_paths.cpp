#include "pls4d/testing/test_paths.hpp"

#include <atomic>
#include <random>
#include <string>

#include <unistd.h>

namespace pls4d::testing {

std::optional<std::filesystem::path> sharedDataDir() {
  const std::filesystem::path p = PLS4D_SHARED_DATA_DIR;
  if (std::filesystem::is_directory(p)) return std::filesystem::weakly_canonical(p);
  return std::nullopt;
}

std::optional<std::filesystem::path> realMiniDataset() {
  auto shared = sharedDataDir();
  if (!shared) return std::nullopt;
  auto p = *shared / "semantickitti-mini";
  if (!std::filesystem::is_directory(p / "sequences")) return std::nullopt;
  return p;
}

RealDataAction realDataAction(bool data_present, const char* ci_env) {
  if (data_present) return RealDataAction::kRun;
  return ci_env != nullptr && std::string(ci_env) == "true" ? RealDataAction::kFail : RealDataAction::kSkip;
}

std::filesystem::path binaryDir() { return PLS4D_BINARY_DIR; }

TempDir::TempDir(const std::string& prefix) {
  static std::atomic<int> counter{0};
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() /
          (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace pls4d::testing
