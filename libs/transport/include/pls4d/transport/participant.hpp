#pragma once
#include <cstdint>
#include <string>

#include "pls4d/transport/entity.hpp"

namespace pls4d::transport {

inline constexpr std::uint32_t kDefaultDomain = 0xFFFFFFFFu;  // DDS_DOMAIN_DEFAULT: from the XML

// A DDS domain participant. Call prepareTransport() (environment.hpp) first so the shipped
// loopback configuration is used and socket-buffer limits are checked.
class Participant {
 public:
  explicit Participant(std::uint32_t domain = kDefaultDomain);
  std::int32_t handle() const { return entity_.handle(); }

 private:
  Entity entity_;
};

}  // namespace pls4d::transport
