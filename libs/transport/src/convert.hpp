#pragma once
// The one place where C++ messages (messages.hpp) meet the idlc-generated C types.
// toIdl borrows the message's vectors (sequences with _release = false), so publishing copies
// the data once, straight into the serialised sample; fromIdl copies out of a loaned sample.
#include <array>
#include <string>
#include <vector>

#include "labelled_points.h"
#include "pls4d.h"
#include "pls4d/core/error.hpp"
#include "pls4d/transport/messages.hpp"

namespace pls4d::transport::detail {

// Storage a borrowed IDL sample needs beyond the message itself.
struct Scratch {
  std::vector<pls4d_msg_StageStamp> trace;
  std::vector<std::array<char, 33>> names;
  std::vector<sensor_msgs_msg_dds__PointField_> fields;
  std::vector<pls4d_msgs_msg_dds__Instance_> instances;
};

template <typename M>
struct IdlTraits;

#define PLS4D_IDL_TRAITS(M)                                                      \
  template <>                                                                    \
  struct IdlTraits<M> {                                                          \
    using Idl = pls4d_msg_##M;                                                   \
    static const dds_topic_descriptor_t* descriptor() { return &pls4d_msg_##M##_desc; } \
  };                                                                             \
  void toIdl(const M& m, pls4d_msg_##M& out, Scratch& scratch);                 \
  void fromIdl(const pls4d_msg_##M& in, M& out, const std::string& where);

PLS4D_IDL_TRAITS(RawScan)
PLS4D_IDL_TRAITS(ScanPose)
PLS4D_IDL_TRAITS(GroundTruthLabels)
PLS4D_IDL_TRAITS(Volume4D)
PLS4D_IDL_TRAITS(NetworkOutput)
PLS4D_IDL_TRAITS(LabelledScan)
PLS4D_IDL_TRAITS(ScanFeedback)
PLS4D_IDL_TRAITS(MetricsReport)
PLS4D_IDL_TRAITS(StageTiming)
PLS4D_IDL_TRAITS(ServiceStatus)
#undef PLS4D_IDL_TRAITS

// The public, ROS 2-shaped outputs (idl/labelled_points.idl): ROS type names, no pls4d Header.
#define PLS4D_ROS_IDL_TRAITS(M, IDL)                                             \
  template <>                                                                    \
  struct IdlTraits<M> {                                                          \
    using Idl = IDL;                                                             \
    static const dds_topic_descriptor_t* descriptor() { return &IDL##_desc; }    \
  };                                                                             \
  void toIdl(const M& m, IDL& out, Scratch& scratch);                            \
  void fromIdl(const IDL& in, M& out, const std::string& where);
PLS4D_ROS_IDL_TRAITS(PointCloud2, sensor_msgs_msg_dds__PointCloud2_)
PLS4D_ROS_IDL_TRAITS(InstanceArray, pls4d_msgs_msg_dds__InstanceArray_)
#undef PLS4D_ROS_IDL_TRAITS

// Rejects a sample of another schema version without converting it (every pls4d message
// embeds a Header; the ROS-shaped outputs follow ROS's definitions and carry none).
template <typename Idl>
void checkSchemaVersion(const Idl& sample, const std::string& topic) {
  const std::uint32_t version = sample.header.schema_version;
  if (version != kSchemaVersion)
    throw Error(ErrorCode::kMismatch, topic,
                "sample from sensor '" + std::string(sample.sensor_id) + "' has schema version " +
                    std::to_string(version) + " but this service was built for schema version " +
                    std::to_string(kSchemaVersion) + " (idl/pls4d.idl): rebuild the older service");
}
inline void checkSchemaVersion(const sensor_msgs_msg_dds__PointCloud2_&, const std::string&) {}
inline void checkSchemaVersion(const pls4d_msgs_msg_dds__InstanceArray_&, const std::string&) {}

}  // namespace pls4d::transport::detail
