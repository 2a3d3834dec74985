#include "dds_qos.hpp"

namespace pls4d::transport::detail {

QosPtr makeEntityQos(const QosProfile& p) {
  QosPtr q(dds_create_qos());
  dds_qset_reliability(q.get(),
                       p.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                               : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(p.max_blocking_time_ms));
  dds_qset_history(q.get(), p.history == History::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                   p.depth);
  dds_qset_resource_limits(q.get(), p.max_samples, p.max_instances, p.max_samples_per_instance);
  dds_qset_durability(q.get(), p.durability == Durability::kVolatile ? DDS_DURABILITY_VOLATILE
                                                                     : DDS_DURABILITY_TRANSIENT_LOCAL);
  if (p.durability == Durability::kTransientLocal) {
    // What a late joiner gets: the last durable_depth samples per instance (Cyclone keeps them
    // in the writer's history cache beside the unacknowledged ones).
    dds_qset_durability_service(q.get(), 0, DDS_HISTORY_KEEP_LAST, p.durable_depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  if (p.liveliness_lease_ms > 0) {
    dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(p.liveliness_lease_ms));
  }
  return q;
}

QosPtr makePartitionQos(const std::string& partition) {
  QosPtr q(dds_create_qos());
  if (!partition.empty()) dds_qset_partition1(q.get(), partition.c_str());
  return q;
}

}  // namespace pls4d::transport::detail
