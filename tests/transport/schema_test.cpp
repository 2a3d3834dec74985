#include "dds_fixture.hpp"
#include "pls4d/core/error.hpp"

namespace pls4d::transport::testing {
namespace {

class SchemaVersionTest : public DdsTest {};

TEST_F(SchemaVersionTest, SampleOfAnotherVersionIsReportedWithTopicAndBothVersions) {
  Topic<LabelledScan> topic(participant(), uniqueTopic("schema"));
  Reader<LabelledScan> reader(topic, lossless());
  Writer<LabelledScan> writer(topic, lossless());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(5)));
  LabelledScan stale;
  stale.header.sensor_id = "s";
  stale.header.schema_version = kSchemaVersion + 1;  // a service built from another schema
  writer.write(stale);

  WaitSet ws(participant());
  ws.attach(reader);
  ASSERT_GT(ws.wait(std::chrono::seconds(5)), 0);
  try {
    reader.take();
    FAIL() << "mismatch not detected";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.code(), ErrorCode::kMismatch);
    EXPECT_EQ(e.where(), topic.name());
    EXPECT_NE(msg.find("schema version " + std::to_string(kSchemaVersion + 1)), std::string::npos) << msg;
    EXPECT_NE(msg.find("schema version " + std::to_string(kSchemaVersion) + " "), std::string::npos) << msg;
  }
  // The loan was returned: the reader keeps working for well-formed samples.
  LabelledScan good;
  good.header.sensor_id = "s";
  good.header.frame = 3;
  writer.write(good);
  const auto got = takeN(reader, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got.front().header.frame, 3u);
}

}  // namespace
}  // namespace pls4d::transport::testing
