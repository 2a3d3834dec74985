#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/service/logging.hpp"
#include "pls4d/service/options.hpp"

namespace pls4d::service {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    parseCommonOptions(yaml, "s.yaml");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    return e.what();
  }
  return "";
}

TEST(CommonOptionsTest, ShippedServicesYamlLoads) {
  const auto o = loadCommonOptions(configPath("services.yaml"));
  EXPECT_FALSE(o.sensor_id.empty());
  EXPECT_LE(o.domain, 232u);
}

TEST(CommonOptionsTest, ReadsEveryField) {
  const auto o = parseCommonOptions(
      "common: {sensor_id: front, domain: 5, log_level: debug, publish_timing: false, status_period_ms: 250,\n"
      "  mmap_threshold_kb: 64, heap_release_period_ms: 0, heap_keep_mb: 8}\n",
      "s.yaml");
  EXPECT_EQ(o.status_period_ms, 250u);
  EXPECT_EQ(o.mmap_threshold_kb, 64u);
  EXPECT_EQ(o.heap_release_period_ms, 0u);
  EXPECT_EQ(o.heap_keep_mb, 8u);
  EXPECT_EQ(o.sensor_id, "front");
  EXPECT_EQ(o.domain, 5u);
  EXPECT_EQ(o.log_level, "debug");
  EXPECT_FALSE(o.publish_timing);
}

TEST(CommonOptionsTest, CommandLineOverridesYaml) {
  CLI::App app;
  CommonCli cli;
  addCommonOptions(app, cli);
  const std::string config = "--config=" + configPath("services.yaml");
  std::vector<std::string> args = {"--log-level", "warn", "--domain", "9", "--sensor", "rear", config};
  std::reverse(args.begin(), args.end());  // CLI11 parses a reversed vector
  app.parse(args);
  const auto o = resolveCommonOptions(cli);
  EXPECT_EQ(o.sensor_id, "rear");
  EXPECT_EQ(o.domain, 9u);
  EXPECT_EQ(o.log_level, "warn");
}

TEST(CommonOptionsTest, RejectsUnknownKeyNamingIt) {
  EXPECT_NE(errorOf("common: {sensor: x}\n").find("common.sensor"), std::string::npos);
}

TEST(CommonOptionsTest, RejectsMissingSection) { EXPECT_NE(errorOf("other: 1\n").find("common"), std::string::npos); }

TEST(CommonOptionsTest, RejectsOutOfRangeDomain) {
  EXPECT_NE(errorOf("common: {domain: 300}\n").find("common.domain"), std::string::npos);
}

TEST(CommonOptionsTest, RejectsNegativePeriodsAndThresholdsNamingThem) {
  EXPECT_NE(errorOf("common: {status_period_ms: -1}\n").find("common.status_period_ms"), std::string::npos);
  EXPECT_NE(errorOf("common: {mmap_threshold_kb: -8}\n").find("common.mmap_threshold_kb"), std::string::npos);
  EXPECT_NE(errorOf("common: {heap_release_period_ms: 1e12}\n").find("common.heap_release_period_ms"),
            std::string::npos);
  EXPECT_NE(errorOf("common: {heap_keep_mb: -1}\n").find("common.heap_keep_mb"), std::string::npos);
  EXPECT_NE(errorOf("common: {heap_keep_mb: 4096}\n").find("common.heap_keep_mb"), std::string::npos);
}

TEST(CommonOptionsTest, RejectsNonNumericDomain) { EXPECT_FALSE(errorOf("common: {domain: zero}\n").empty()); }

TEST(CommonOptionsTest, RejectsUnknownLogLevel) {
  EXPECT_NE(errorOf("common: {log_level: loud}\n").find("loud"), std::string::npos);
}

TEST(CommonOptionsTest, RejectsEmptySensorId) { EXPECT_FALSE(errorOf("common: {sensor_id: ''}\n").empty()); }

TEST(CommonOptionsTest, MissingFileIsAnIoError) {
  try {
    loadCommonOptions("/nonexistent/services.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
  }
}

TEST(LoggingTest, ParsesKnownLevelsAndRejectsOthers) {
  EXPECT_EQ(parseLogLevel("debug", "x"), spdlog::level::debug);
  EXPECT_EQ(parseLogLevel("off", "x"), spdlog::level::off);
  EXPECT_THROW(parseLogLevel("verbose", "x"), Error);
}

}  // namespace
}  // namespace pls4d::service
