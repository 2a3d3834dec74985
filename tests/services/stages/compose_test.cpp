// docker/docker-compose.yml is checked with `docker-compose config` (no Docker engine here).
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace {

TEST(ComposeTest, ComposeFileValidatesAndRunsTheServicesOnTheHostNetwork) {
  if (std::system("command -v docker-compose > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "docker-compose not installed: compose file not checked";
  const std::string file = std::string(PLS4D_SOURCE_DIR) + "/docker/docker-compose.yml";
  const std::string out = ::testing::TempDir() + "/compose_config.yml";
  ASSERT_EQ(std::system(("docker-compose -f " + file + " config > " + out + " 2>&1").c_str()), 0);
  for (const char* s :
       {"scan_ingest", "ego_align", "volume_sampler", "inference", "tracker", "metrics_sink", "public_output"}) {
    EXPECT_EQ(std::system(("grep -q '^  " + std::string(s) + ":' " + out).c_str()), 0) << s;
  }
  // DDS must stay on loopback: every service on the host network, none on a bridge.
  EXPECT_EQ(std::system(("test $(grep -c 'network_mode: host' " + out + ") -eq 7").c_str()), 0);
}

}  // namespace
