#pragma once
#include <memory>
#include <string>

#include <dds/dds.h>

#include "pls4d/transport/qos.hpp"

namespace pls4d::transport::detail {

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Reliability, history, resource limits and durability of a profile, spelled out.
QosPtr makeEntityQos(const QosProfile& profile);
// A publisher/subscriber QoS with one partition (none when empty).
QosPtr makePartitionQos(const std::string& partition);

}  // namespace pls4d::transport::detail
