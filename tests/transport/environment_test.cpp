#include <fstream>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/testing/test_paths.hpp"
#include "pls4d/transport/environment.hpp"

namespace pls4d::transport {
namespace {

void writeText(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

EnvironmentOptions fakeProc(const pls4d::testing::TempDir& dir, std::uint64_t rmem, std::uint64_t wmem) {
  EnvironmentOptions o;
  o.cyclonedds_xml = configPath("cyclonedds.xml");
  o.rmem_max_path = (dir.path() / "rmem_max").string();
  o.wmem_max_path = (dir.path() / "wmem_max").string();
  writeText(o.rmem_max_path, std::to_string(rmem) + "\n");
  writeText(o.wmem_max_path, std::to_string(wmem) + "\n");
  return o;
}

TEST(EnvironmentTest, ShippedConfigAsksForFourMegabyteBuffersWithoutAFloor) {
  EXPECT_EQ(configuredBufferSize(configPath("cyclonedds.xml"), "SocketReceiveBufferSize", "max"), 4u << 20);
  EXPECT_EQ(configuredBufferSize(configPath("cyclonedds.xml"), "SocketSendBufferSize", "max"), 4u << 20);
  // A min would make Cyclone refuse to start on a stock kernel (net.core.rmem_max 212992).
  EXPECT_EQ(configuredBufferSize(configPath("cyclonedds.xml"), "SocketReceiveBufferSize", "min"), 0u);
  EXPECT_EQ(configuredBufferSize(configPath("cyclonedds.xml"), "SocketSendBufferSize", "min"), 0u);
}

TEST(EnvironmentTest, StockRmemMaxGivesOneWarningWithSysctlFixAndConfigElement) {
  pls4d::testing::TempDir dir;
  const auto o = fakeProc(dir, 212992, 8u << 20);
  std::vector<std::string> warnings;
  ASSERT_NO_THROW(warnings = checkSocketBufferLimits(o));
  ASSERT_EQ(warnings.size(), 1u);
  const std::string& msg = warnings[0];
  EXPECT_NE(msg.find(o.rmem_max_path), std::string::npos) << msg;
  EXPECT_NE(msg.find("212992"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sysctl -w net.core.rmem_max=" + std::to_string(4u << 20)), std::string::npos) << msg;
  EXPECT_NE(msg.find("SocketReceiveBufferSize"), std::string::npos) << msg;
}

TEST(EnvironmentTest, SmallWmemMaxIsReportedToo) {
  pls4d::testing::TempDir dir;
  const auto warnings = checkSocketBufferLimits(fakeProc(dir, 8u << 20, 1000));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("net.core.wmem_max"), std::string::npos) << warnings[0];
}

TEST(EnvironmentTest, BothCapsLowGiveOneWarningNamingBoth) {
  pls4d::testing::TempDir dir;
  const auto warnings = checkSocketBufferLimits(fakeProc(dir, 212992, 212992));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("sysctl -w net.core.rmem_max=4194304 net.core.wmem_max=4194304"), std::string::npos)
      << warnings[0];
}

TEST(EnvironmentTest, AMinAboveTheCapIsAnErrorThatNamesTheFix) {
  pls4d::testing::TempDir dir;
  auto o = fakeProc(dir, 212992, 8u << 20);
  o.cyclonedds_xml = (dir.path() / "floor.xml").string();
  writeText(o.cyclonedds_xml, "<CycloneDDS><Internal><SocketReceiveBufferSize min=\"4MB\"/></Internal></CycloneDDS>");
  try {
    checkSocketBufferLimits(o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.code(), ErrorCode::kTransport);
    EXPECT_EQ(e.where(), o.rmem_max_path);
    EXPECT_NE(msg.find("sysctl -w net.core.rmem_max=" + std::to_string(4u << 20)), std::string::npos) << msg;
    EXPECT_NE(msg.find("SocketReceiveBufferSize min"), std::string::npos) << msg;
  }
}

TEST(EnvironmentTest, LargeEnoughLimitsPass) {
  pls4d::testing::TempDir dir;
  EXPECT_TRUE(checkSocketBufferLimits(fakeProc(dir, 4u << 20, 16u << 20)).empty());
}

TEST(EnvironmentTest, MissingProcFileIsSkipped) {
  EnvironmentOptions o;
  o.cyclonedds_xml = configPath("cyclonedds.xml");
  o.rmem_max_path = "/nonexistent/rmem_max";
  o.wmem_max_path = "/nonexistent/wmem_max";
  EXPECT_NO_THROW(checkSocketBufferLimits(o));
}

TEST(EnvironmentTest, GarbageInProcFileIsAFormatError) {
  pls4d::testing::TempDir dir;
  auto o = fakeProc(dir, 1, 1);
  writeText(o.rmem_max_path, "lots\n");
  try {
    checkSocketBufferLimits(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat);
  }
}

TEST(EnvironmentTest, ParsesCycloneMemorySizes) {
  EXPECT_EQ(parseMemorySize("65000B", "x"), 65000u);
  EXPECT_EQ(parseMemorySize("64kB", "x"), 64u << 10);
  EXPECT_EQ(parseMemorySize("4 MiB", "x"), 4u << 20);
  EXPECT_EQ(parseMemorySize("123", "x"), 123u);
  EXPECT_THROW(parseMemorySize("4 parsecs", "x"), Error);
  EXPECT_THROW(parseMemorySize("MB", "x"), Error);
}

TEST(EnvironmentTest, UnparsableMinInXmlNamesTheElement) {
  pls4d::testing::TempDir dir;
  const auto xml = dir.path() / "c.xml";
  writeText(xml, "<CycloneDDS><Internal><SocketReceiveBufferSize min=\"huge\"/></Internal></CycloneDDS>");
  try {
    configuredBufferSize(xml.string(), "SocketReceiveBufferSize", "min");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SocketReceiveBufferSize"), std::string::npos) << e.what();
  }
}

TEST(EnvironmentTest, ShippedConfigIsLoopbackOnly) {
  std::ifstream in(configPath("cyclonedds.xml"));
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
}

}  // namespace
}  // namespace pls4d::transport
