#include "dds_fixture.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/transport/dds_error.hpp"

namespace pls4d::transport::testing {
namespace {

class DdsErrorTest : public DdsTest {};

TEST_F(DdsErrorTest, InconsistentQosIsATransportErrorNamingTheTopic) {
  Topic<RawScan> topic(participant(), uniqueTopic("bad_qos"));
  QosProfile qos = lossless();
  qos.max_samples = 2;
  qos.max_samples_per_instance = 4;  // more per instance than in total: DDS rejects it
  try {
    Reader<RawScan> reader(topic, qos);
    FAIL() << "inconsistent QoS not reported";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTransport);
    EXPECT_EQ(e.where(), topic.name());
    EXPECT_NE(std::string(e.what()).find("dds_create_reader failed: "), std::string::npos) << e.what();
  }
}

TEST_F(DdsErrorTest, InvalidTopicNameIsATransportError) {
  try {
    Topic<RawScan> bad(participant(), "");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTransport);
  }
}

TEST(DdsErrorCodeTest, NegativeReturnCodeBecomesErrorWithDdsText) {
  EXPECT_EQ(checkDds(5, "t", "op"), 5);
  try {
    checkDds(-3 /* DDS_RETCODE_BAD_PARAMETER */, "pls4d/raw_scan", "dds_write");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTransport);
    EXPECT_EQ(e.where(), "pls4d/raw_scan");
    EXPECT_NE(std::string(e.what()).find("Bad Parameter"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pls4d::transport::testing
