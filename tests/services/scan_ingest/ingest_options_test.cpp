#include <fstream>

#include <gtest/gtest.h>

#include "ingest_options.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/testing/test_paths.hpp"

namespace pls4d::scan_ingest {
namespace {

std::string errorOf(const std::string& yaml) {
  pls4d::testing::TempDir dir;
  const auto path = (dir.path() / "ingest.yaml").string();
  std::ofstream(path) << yaml;
  try {
    loadIngestOptions(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig);
    return e.what();
  }
  return "";
}

TEST(IngestOptionsTest, ShippedYamlLoads) {
  const auto o = loadIngestOptions(configPath("scan_ingest.yaml"));
  EXPECT_GE(o.rate_hz, 0.0);
  EXPECT_GE(o.wait_for_readers_s, 0.0);
  EXPECT_GE(o.ground_truth_readers, 0);
}

TEST(IngestOptionsTest, RejectsNegativeRate) {
  EXPECT_NE(errorOf("scan_ingest: {rate_hz: -1}\n").find("scan_ingest.rate_hz"), std::string::npos);
}

TEST(IngestOptionsTest, ReadsTheReplayWindowAndRejectsANegativeOne) {
  pls4d::testing::TempDir dir;
  const auto path = (dir.path() / "ingest.yaml").string();
  std::ofstream(path) << "scan_ingest: {rate_hz: 0, max_in_flight: 3, max_in_flight_wait_ms: 250}\n";
  const auto o = loadIngestOptions(path);
  EXPECT_EQ(o.max_in_flight, 3);
  EXPECT_EQ(o.max_in_flight_wait_ms, 250);
  EXPECT_NE(errorOf("scan_ingest: {max_in_flight: -1}\n").find("scan_ingest.max_in_flight"), std::string::npos);
  EXPECT_NE(errorOf("scan_ingest: {max_in_flight_wait_ms: -5}\n").find("scan_ingest.max_in_flight_wait_ms"),
            std::string::npos);
}

TEST(IngestOptionsTest, RejectsNegativeGroundTruthReaders) {
  EXPECT_NE(errorOf("scan_ingest: {ground_truth_readers: -1}\n").find("scan_ingest.ground_truth_readers"),
            std::string::npos);
}

TEST(IngestOptionsTest, RejectsUnknownKey) {
  EXPECT_NE(errorOf("scan_ingest: {rate: 5}\n").find("scan_ingest.rate"), std::string::npos);
}

TEST(IngestOptionsTest, RejectsNonNumericRate) { EXPECT_FALSE(errorOf("scan_ingest: {rate_hz: fast}\n").empty()); }

TEST(IngestOptionsTest, MissingFileIsAnIoError) {
  try {
    loadIngestOptions("/nonexistent/scan_ingest.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
  }
}

}  // namespace
}  // namespace pls4d::scan_ingest
