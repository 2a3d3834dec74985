#pragma once
#include <string>

#include "pls4d/transport/entity.hpp"
#include "pls4d/transport/messages.hpp"
#include "pls4d/transport/participant.hpp"

namespace pls4d::transport {

// A DDS topic carrying message type M (one of messages.hpp); instantiated in src/topic.cpp.
template <typename M>
class Topic {
 public:
  Topic(const Participant& participant, std::string name);
  const std::string& name() const { return name_; }
  std::int32_t handle() const { return entity_.handle(); }
  std::int32_t participant() const { return participant_; }

 private:
  std::int32_t participant_;
  std::string name_;
  Entity entity_;
};

}  // namespace pls4d::transport
