#include "pls4d/interop/ros_cdr.hpp"

#include <cstring>
#include <functional>

#include <gtest/gtest.h>

#include "pls4d/core/error.hpp"
#include "pls4d/core/label_config.hpp"
#include "pls4d/interop/labelled_points.hpp"

namespace pls4d::interop {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Header 1.000000002 s "v", one FLOAT32 field "x", one 4-byte point.
PointCloud2 tinyCloud() {
  PointCloud2 c;
  c.header.stamp = {1, 2};
  c.header.frame_id = "v";
  c.height = 1;
  c.width = 1;
  c.fields = {{"x", 0, PointField::kFloat32, 1}};
  c.point_step = 4;
  c.row_step = 4;
  c.data = {0xAA, 0xBB, 0xCC, 0xDD};
  c.is_dense = true;
  return c;
}

// Offsets in the comments count from the byte after the encapsulation header, as CDR aligns.
const Bytes kTinyCloudBytes = {
    0x00, 0x01, 0x00, 0x00,  // encapsulation CDR_LE, options 0
    0x01, 0x00, 0x00, 0x00,  //  0 header.stamp.sec = 1
    0x02, 0x00, 0x00, 0x00,  //  4 header.stamp.nanosec = 2
    0x02, 0x00, 0x00, 0x00,  //  8 frame_id length 2 (incl. NUL)
    'v',  0x00, 0x00, 0x00,  // 12 "v" NUL, 2 bytes padding to 16
    0x01, 0x00, 0x00, 0x00,  // 16 height
    0x01, 0x00, 0x00, 0x00,  // 20 width
    0x01, 0x00, 0x00, 0x00,  // 24 fields count 1
    0x02, 0x00, 0x00, 0x00,  // 28 fields[0].name length 2
    'x',  0x00, 0x00, 0x00,  // 32 "x" NUL, padding to 36
    0x00, 0x00, 0x00, 0x00,  // 36 offset 0
    0x07, 0x00, 0x00, 0x00,  // 40 datatype FLOAT32, padding to 44
    0x01, 0x00, 0x00, 0x00,  // 44 count 1
    0x00, 0x00, 0x00, 0x00,  // 48 is_bigendian false, padding to 52
    0x04, 0x00, 0x00, 0x00,  // 52 point_step
    0x04, 0x00, 0x00, 0x00,  // 56 row_step
    0x04, 0x00, 0x00, 0x00,  // 60 data length 4 (no padding for octets)
    0xAA, 0xBB, 0xCC, 0xDD,  // 64 data
    0x01, 0x00, 0x00, 0x00,  // 68 is_dense true, then zeros to a multiple of 4 (rmw_cyclonedds)
};
constexpr std::size_t kTinyCloudUnpadded = 4 + 69;  // the bytes up to and including is_dense

InstanceArray tinyInstances() {
  InstanceArray a;
  a.header.stamp = {3, 0};
  a.header.frame_id = "";
  a.sequence_id = "08";
  a.frame = 5;
  Instance i;
  i.track_id = 7;
  i.semantic_id = 10;
  i.point_count = 2;
  i.centroid = {1.0f, 2.0f, -1.0f};
  i.box_min = {0.5f, 0.5f, 0.5f};
  i.box_max = {2.0f, 2.0f, 2.0f};
  i.has_velocity = true;
  i.velocity = {1.0f, 0.0f, 0.0f};
  a.instances = {i};
  return a;
}

const Bytes kTinyInstancesBytes = {
    0x00, 0x01, 0x00, 0x00,                          // encapsulation
    0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  //  0 stamp 3 s, 0 ns
    0x01, 0x00, 0x00, 0x00,                          //  8 frame_id "" is length 1: just the NUL
    0x00, 0x00, 0x00, 0x00,                          // 12 NUL, padding to 16
    0x03, 0x00, 0x00, 0x00, '0',  '8',  0x00, 0x00,  // 16 sequence_id "08", padding to 24
    0x05, 0x00, 0x00, 0x00,                          // 24 frame
    0x01, 0x00, 0x00, 0x00,                          // 28 instances count
    0x07, 0x00, 0x00, 0x00,                          // 32 track_id
    0x0A, 0x00, 0x00, 0x00,                          // 36 semantic_id
    0x02, 0x00, 0x00, 0x00,                          // 40 point_count
    0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0x40,  // 44 centroid 1, 2,
    0x00, 0x00, 0x80, 0xBF,                          //    -1: a fixed array has no count
    0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00, 0x3F,  // 56 box_min 0.5 0.5
    0x00, 0x00, 0x00, 0x3F,                          //    0.5
    0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x00, 0x40,  // 68 box_max 2 2
    0x00, 0x00, 0x00, 0x40,                          //    2
    0x01, 0x00, 0x00, 0x00,                          // 80 has_velocity, padding to 84
    0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0x00,  // 84 velocity 1 0
    0x00, 0x00, 0x00, 0x00,                          //    0; 100 bytes: no padding
};

// The decoder's error for `bytes`, which must be kFormat naming the message type.
std::string formatError(const std::function<void()>& decode) {
  try {
    decode();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFormat) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected a kFormat error";
  return {};
}
std::string cloudError(const Bytes& bytes) {
  return formatError([&] { decodePointCloud2Cdr(bytes); });
}
std::string instancesError(const Bytes& bytes) {
  return formatError([&] { decodeInstanceArrayCdr(bytes); });
}
void putU32(Bytes& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

TEST(RosCdrTest, TinyPointCloud2HasTheHandComputedBytes) {
  EXPECT_EQ(encodeCdr(tinyCloud()), kTinyCloudBytes);
  EXPECT_EQ(decodePointCloud2Cdr(kTinyCloudBytes), tinyCloud());
}

TEST(RosCdrTest, TinyInstanceArrayHasTheHandComputedBytes) {
  EXPECT_EQ(encodeCdr(tinyInstances()), kTinyInstancesBytes);
  EXPECT_EQ(decodeInstanceArrayCdr(kTinyInstancesBytes), tinyInstances());
}

TEST(RosCdrTest, LabelledCloudRoundTrips) {
  const LabelConfig config = LabelConfig::loadDefault();
  PointCloud scan;
  std::vector<std::uint32_t> labels;
  for (int i = 0; i < 100; ++i) {
    scan.push_back(0.5f * i, -0.25f * i, 1.0f + i, 0.01f * i);
    labels.push_back(i % 3 == 0 ? (10u | (static_cast<std::uint32_t>(i) << 16)) : 40u);
  }
  const PointCloud2 cloud = makeLabelledPointCloud(scan, labels, config, 1'234'567'890'123, "velodyne");
  const Bytes bytes = encodeCdr(cloud);
  EXPECT_EQ(decodePointCloud2Cdr(bytes), cloud);
  EXPECT_EQ(labelledPointAt(decodePointCloud2Cdr(bytes), 99).label, labels[99]);
}

TEST(RosCdrTest, InstanceArrayRoundTripsEmptyAndFull) {
  InstanceArray empty;
  empty.header.frame_id = "velodyne";
  EXPECT_EQ(decodeInstanceArrayCdr(encodeCdr(empty)), empty);

  InstanceArray many = tinyInstances();
  for (std::uint32_t k = 0; k < 50; ++k) {
    Instance i = many.instances.front();
    i.track_id = 100 + k;
    i.has_velocity = (k % 2) == 0;
    i.centroid[1] = -static_cast<float>(k);
    many.instances.push_back(i);
  }
  EXPECT_EQ(decodeInstanceArrayCdr(encodeCdr(many)), many);
}

TEST(RosCdrTest, TheFormWithoutPaddingIsAcceptedToo) {
  // What rmw_serialize returns: the same bytes, up to is_dense.
  for (std::size_t n = kTinyCloudUnpadded; n <= kTinyCloudBytes.size(); ++n)
    EXPECT_EQ(
        decodePointCloud2Cdr(Bytes(kTinyCloudBytes.begin(), kTinyCloudBytes.begin() + static_cast<std::ptrdiff_t>(n))),
        tinyCloud());
}

TEST(RosCdrTest, EncodedSizesAreMultiplesOfFour) {
  PointCloud2 c = tinyCloud();
  for (const char* frame : {"", "a", "ab", "abc", "abcd"}) {
    c.header.frame_id = frame;
    EXPECT_EQ(encodeCdr(c).size() % 4, 0u) << frame;
    EXPECT_EQ(decodePointCloud2Cdr(encodeCdr(c)), c);
  }
}

TEST(RosCdrTest, RejectsEmptyInput) {
  EXPECT_NE(cloudError({}).find("encapsulation header"), std::string::npos);
  EXPECT_NE(formatError([] { decodePointCloud2Cdr(nullptr, 0); }).find("CDR sensor_msgs/msg/PointCloud2"),
            std::string::npos);
}

TEST(RosCdrTest, RejectsBigEndianEncapsulation) {
  Bytes be = kTinyCloudBytes;
  be[1] = 0x00;  // CDR_BE
  EXPECT_NE(cloudError(be).find("CDR_LE"), std::string::npos);
}

TEST(RosCdrTest, RejectsEveryTruncationOfAPointCloud2) {
  for (std::size_t n = 0; n < kTinyCloudUnpadded; ++n) {
    SCOPED_TRACE(n);
    cloudError(Bytes(kTinyCloudBytes.begin(), kTinyCloudBytes.begin() + static_cast<std::ptrdiff_t>(n)));
  }
}

TEST(RosCdrTest, RejectsEveryTruncationOfAnInstanceArray) {
  for (std::size_t n = 0; n < kTinyInstancesBytes.size(); ++n) {
    SCOPED_TRACE(n);
    instancesError(Bytes(kTinyInstancesBytes.begin(), kTinyInstancesBytes.begin() + static_cast<std::ptrdiff_t>(n)));
  }
}

TEST(RosCdrTest, RejectsAStringLongerThanTheInput) {
  Bytes b = kTinyCloudBytes;
  putU32(b, 4 + 8, 1000);  // frame_id length
  const std::string what = cloudError(b);
  EXPECT_NE(what.find("header.frame_id"), std::string::npos) << what;
  EXPECT_NE(what.find("truncated"), std::string::npos) << what;
}

TEST(RosCdrTest, RejectsAStringWithoutItsNul) {
  Bytes b = kTinyCloudBytes;
  b[4 + 13] = 'w';  // the NUL after "v"
  EXPECT_NE(cloudError(b).find("NUL"), std::string::npos);
}

TEST(RosCdrTest, RejectsAnAbsurdFieldCount) {
  Bytes b = kTinyCloudBytes;
  putU32(b, 4 + 24, 0xFFFFFFFFu);
  const std::string what = cloudError(b);
  EXPECT_NE(what.find("fields count 4294967295"), std::string::npos) << what;
}

TEST(RosCdrTest, RejectsAFieldCountOneTooLarge) {
  Bytes b = kTinyCloudBytes;
  putU32(b, 4 + 24, 2);  // the second PointField would have to come out of 33 bytes' remains
  cloudError(b);
}

TEST(RosCdrTest, RejectsADataLengthLargerThanTheRest) {
  Bytes b = kTinyCloudBytes;
  putU32(b, 4 + 60, 9);  // 8 bytes follow: data, is_dense, padding
  EXPECT_NE(cloudError(b).find("data count 9 needs at least 9 bytes but 8 are left"), std::string::npos);
  putU32(b, 4 + 60, 0x7FFFFFFFu);
  EXPECT_NE(cloudError(b).find("data count 2147483647"), std::string::npos);
}

TEST(RosCdrTest, RejectsABoolThatIsNeitherZeroNorOne) {
  Bytes b = kTinyCloudBytes;
  b[4 + 68] = 2;  // is_dense
  EXPECT_NE(cloudError(b).find("is_dense"), std::string::npos);
}

TEST(RosCdrTest, RejectsBytesAfterTheMessage) {
  Bytes b = kTinyCloudBytes;
  b.push_back(0);  // one more than the padding
  EXPECT_NE(cloudError(b).find("4 bytes left after the message"), std::string::npos);
}

TEST(RosCdrTest, RejectsAnAbsurdInstanceCount) {
  Bytes b = kTinyInstancesBytes;
  putU32(b, 4 + 28, 0x04000000u);  // 64 Mi instances of 64 bytes
  const std::string what = instancesError(b);
  EXPECT_NE(what.find("CDR pls4d_msgs/msg/InstanceArray"), std::string::npos) << what;
  EXPECT_NE(what.find("instances count 67108864"), std::string::npos) << what;
}

TEST(RosCdrTest, RejectsAnInstanceCountOneTooLarge) {
  Bytes b = kTinyInstancesBytes;
  putU32(b, 4 + 28, 2);
  instancesError(b);
}

}  // namespace
}  // namespace pls4d::interop
