// The runtime image installs only docker/runtime-packages.txt: every shared library that the
// ten binaries load must come from those packages or their Depends (docker/check-runtime-packages).
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "pls4d/testing/test_paths.hpp"

namespace pls4d {
namespace {

TEST(DockerRuntimeTest, RuntimePackagesProvideEveryLibraryOfTheBinaries) {
  if (std::system("command -v dpkg-query > /dev/null 2>&1 && command -v apt-get > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "not a Debian system: runtime packages not checked";
#if defined(__SANITIZE_ADDRESS__)
  // The image ships the product build; this one also loads libasan and libubsan.
  GTEST_SKIP() << "a sanitizer build: its binaries are not what the runtime image carries";
#endif
  std::string command = std::string(PLS4D_SOURCE_DIR) + "/docker/check-runtime-packages";
  for (const char* s : {"pls4d", "scan_ingest", "ego_align", "volume_sampler", "inference", "tracker", "metrics_sink",
                        "public_output"})
    command += " " + (testing::binaryDir() / "services" / s / s).string();
  for (const char* s : {"pls4d-network", "pls4d-pcl"})
    command += " " + (testing::binaryDir() / "services" / "pls4d" / s).string();
  // Exit 1: a library not provided (the script names binary, library and package); 2: cannot check.
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

}  // namespace
}  // namespace pls4d
