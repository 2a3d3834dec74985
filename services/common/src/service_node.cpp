#include "pls4d/service/service_node.hpp"

#include "pls4d/transport/environment.hpp"

namespace pls4d::service {
namespace {

// Before the participant: the environment (CYCLONEDDS_URI, socket-buffer check) must be set.
std::unique_ptr<transport::Participant> makeParticipant(std::uint32_t domain) {
  transport::prepareTransport();
  return std::make_unique<transport::Participant>(domain);
}

}  // namespace

ServiceNode::ServiceNode(const CommonOptions& common)
    : common_(common),
      heap_release_(std::size_t{common.mmap_threshold_kb} * 1024,
                    std::chrono::milliseconds(common.heap_release_period_ms), std::size_t{common.heap_keep_mb} << 20),
      participant_(makeParticipant(common.domain)),
      config_(transport::loadDefaultTransportConfig()),
      waitset_(std::make_unique<transport::WaitSet>(*participant_)) {}

ServiceNode::~ServiceNode() {
  waitset_.reset();
  while (!owned_.empty()) owned_.pop_back();
  participant_.reset();
}

}  // namespace pls4d::service
