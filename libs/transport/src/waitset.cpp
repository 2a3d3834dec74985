#include "pls4d/transport/waitset.hpp"

#include <dds/dds.h>

#include "pls4d/transport/dds_error.hpp"

namespace pls4d::transport {

WaitSet::WaitSet(const Participant& participant)
    : waitset_(checkDds(dds_create_waitset(participant.handle()), "waitset", "dds_create_waitset")),
      guard_(checkDds(dds_create_guardcondition(participant.handle()), "waitset", "dds_create_guardcondition")) {
  checkDds(dds_waitset_attach(waitset_.handle(), guard_.handle(), guard_.handle()), "waitset",
           "dds_waitset_attach(guard)");
}

void WaitSet::attachCondition(std::int32_t condition) {
  checkDds(dds_waitset_attach(waitset_.handle(), condition, condition), "waitset", "dds_waitset_attach");
}

int WaitSet::wait(std::chrono::nanoseconds timeout) {
  return checkDds(dds_waitset_wait(waitset_.handle(), nullptr, 0, timeout.count()), "waitset", "dds_waitset_wait");
}

void WaitSet::requestShutdown() {
  checkDds(dds_set_guardcondition(guard_.handle(), true), "waitset", "dds_set_guardcondition");
}

bool WaitSet::shutdownRequested() const {
  bool triggered = false;
  checkDds(dds_read_guardcondition(guard_.handle(), &triggered), "waitset", "dds_read_guardcondition");
  return triggered;
}

}  // namespace pls4d::transport
