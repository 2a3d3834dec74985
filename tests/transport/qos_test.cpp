#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/paths.hpp"
#include "pls4d/transport/qos.hpp"

namespace pls4d::transport {
namespace {

ErrorCode codeOf(const std::string& yaml) {
  try {
    parseTransportConfig(yaml, "test.yaml");
  } catch (const Error& e) {
    return e.code();
  }
  return ErrorCode::kModel;  // "no error": never a config result
}

std::string messageOf(const std::string& yaml) {
  try {
    parseTransportConfig(yaml, "test.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(QosConfigTest, ShippedFileLoadsWithLosslessAndSensorProfiles) {
  const auto config = loadDefaultTransportConfig();
  const auto& lossless = config.profile("lossless");
  EXPECT_EQ(lossless.reliability, Reliability::kReliable);
  EXPECT_EQ(lossless.history, History::kKeepAll);
  EXPECT_GT(lossless.max_samples, 0);
  const auto& sensor = config.profile("sensor");
  EXPECT_EQ(sensor.reliability, Reliability::kBestEffort);
  EXPECT_EQ(sensor.history, History::kKeepLast);
  for (const auto& [key, topic] : config.topics) {
    EXPECT_FALSE(topic.name.empty()) << key;
    EXPECT_NO_THROW(config.profile(topic.profile)) << key;
  }
}

TEST(QosConfigTest, EveryShippedQosYamlLoads) {
  for (const auto& entry : std::filesystem::directory_iterator(defaultConfigDir()))
    if (entry.path().filename().string().rfind("qos", 0) == 0 && entry.path().extension() == ".yaml") {
      EXPECT_NO_THROW(loadTransportConfig(entry.path().string())) << entry.path();
    }
}

TEST(QosConfigTest, ReadsEveryField) {
  const auto c = parseTransportConfig(
      "profiles:\n  p:\n    reliability: best_effort\n    history: keep_last\n    depth: 7\n"
      "    max_samples: 30\n    max_instances: 2\n    max_samples_per_instance: 15\n"
      "    max_blocking_time_ms: 250\n    durability: transient_local\n    liveliness_lease_ms: 1500\n"
      "topics:\n  t: {name: a/b, profile: p}\n",
      "test.yaml");
  const auto& p = c.topicProfile("t");
  EXPECT_EQ(p.reliability, Reliability::kBestEffort);
  EXPECT_EQ(p.depth, 7);
  EXPECT_EQ(p.max_samples, 30);
  EXPECT_EQ(p.max_instances, 2);
  EXPECT_EQ(p.max_samples_per_instance, 15);
  EXPECT_EQ(p.max_blocking_time_ms, 250);
  EXPECT_EQ(p.durability, Durability::kTransientLocal);
  EXPECT_EQ(p.liveliness_lease_ms, 1500);
  EXPECT_EQ(c.topic("t").name, "a/b");
}

TEST(QosConfigTest, StatusTopicHasALivelinessLeaseAndTheOtherTopicsNone) {
  const auto config = loadDefaultTransportConfig();
  EXPECT_GT(config.topicProfile("status").liveliness_lease_ms, 0);
  EXPECT_FALSE(config.topic("status").partitioned);  // one place for every sensor's workers
  EXPECT_EQ(config.topicProfile("raw_scan").liveliness_lease_ms, 0);
}

TEST(QosConfigTest, RejectsANegativeLivelinessLeaseNamingIt) {
  const auto msg = messageOf(
      "profiles:\n  p: {reliability: best_effort, history: keep_last, depth: 1, liveliness_lease_ms: -5}\n");
  EXPECT_NE(msg.find("profiles.p.liveliness_lease_ms"), std::string::npos) << msg;
}

TEST(QosConfigTest, RejectsUnknownReliabilityNamingTheField) {
  const auto msg = messageOf("profiles:\n  p: {reliability: sometimes, history: keep_all, max_samples: 4}\n");
  EXPECT_NE(msg.find("profiles.p.reliability"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sometimes"), std::string::npos) << msg;
}

TEST(QosConfigTest, RejectsUnknownKey) {
  const auto msg = messageOf("profiles:\n  p: {reliability: reliable, history: keep_all, max_samples: 4, dept: 3}\n");
  EXPECT_NE(msg.find("profiles.p.dept"), std::string::npos) << msg;
}

TEST(QosConfigTest, RejectsUnboundedReliableKeepAll) {
  EXPECT_EQ(codeOf("profiles:\n  p: {reliability: reliable, history: keep_all}\n"), ErrorCode::kConfig);
}

TEST(QosConfigTest, RejectsKeepLastWithoutDepth) {
  EXPECT_EQ(codeOf("profiles:\n  p: {reliability: reliable, history: keep_last}\n"), ErrorCode::kConfig);
}

TEST(QosConfigTest, RejectsNonNumericLimit) {
  EXPECT_EQ(codeOf("profiles:\n  p: {reliability: reliable, history: keep_all, max_samples: many}\n"),
            ErrorCode::kConfig);
}

TEST(QosConfigTest, RejectsTopicWithUnknownProfile) {
  const auto msg = messageOf("profiles:\n  p: {reliability: best_effort, history: keep_last, depth: 1}\n"
                             "topics:\n  t: {name: x, profile: q}\n");
  EXPECT_NE(msg.find("topics.t.profile"), std::string::npos) << msg;
}

TEST(QosConfigTest, RejectsMorePerInstanceThanInTotal) {
  const auto msg = messageOf(
      "profiles:\n  p: {reliability: reliable, history: keep_all, max_samples: 2, max_samples_per_instance: 4}\n");
  EXPECT_NE(msg.find("max_samples_per_instance"), std::string::npos) << msg;
}

TEST(QosConfigTest, RejectsRepeatedNamesAndKeysAndTopLevelTypos) {
  const std::string p = "  p: {reliability: best_effort, history: keep_last, depth: 1}\n";
  // A repeated profile: yaml-cpp would silently use the first one.
  EXPECT_NE(messageOf("profiles:\n" + p + p).find("profiles.p"), std::string::npos);
  EXPECT_NE(messageOf("profiles:\n  p: {reliability: best_effort, history: keep_last, depth: 1, depth: 2}\n")
                .find("profiles.p.depth"),
            std::string::npos);
  EXPECT_NE(messageOf("profiles:\n" + p + "topic:\n  t: {name: x, profile: p}\n").find("topic"), std::string::npos);
  EXPECT_NE(messageOf("profiles:\n  p: {reliability: reliable, history: keep_all, max_samples: 4, "
                      "max_blocking_time_ms: -5}\n")
                .find("max_blocking_time_ms"),
            std::string::npos);
}

TEST(QosConfigTest, RejectsMalformedYaml) {
  EXPECT_EQ(codeOf("profiles: [unclosed\n"), ErrorCode::kConfig);
}

TEST(QosConfigTest, MissingFileIsAnIoError) {
  try {
    loadTransportConfig("/nonexistent/qos.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kIo);
    EXPECT_EQ(e.where(), "/nonexistent/qos.yaml");
  }
}

TEST(QosConfigTest, UnknownProfileLookupNamesIt) {
  const auto c = loadDefaultTransportConfig();
  try {
    c.profile("nope");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos);
  }
}

}  // namespace
}  // namespace pls4d::transport
