#include "pls4d/service/sample_guard.hpp"

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"

namespace pls4d::service {

bool SampleGuard::run(const std::string& topic, std::string sequence, std::uint32_t frame,
                      const std::function<void()>& work) {
  try {
    work();
    return true;
  } catch (const Error& e) {
    drop(topic, sequence, frame, e);
    return false;
  }
}

void SampleGuard::drop(const std::string& topic, const std::string& sequence, std::uint32_t frame,
                       const std::exception& error) {
  ++dropped_;
  spdlog::error("{}: sample of {} (sequence {}, frame {}) dropped: {} [{} dropped so far]", service_, topic, sequence,
                frame, error.what(), dropped_);
}

}  // namespace pls4d::service
