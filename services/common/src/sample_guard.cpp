#include "pls4d/service/sample_guard.hpp"

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"
#include "pls4d/service/status_reporter.hpp"

namespace pls4d::service {

bool SampleGuard::run(const std::string& topic, std::string sequence, std::uint32_t frame,
                      const std::function<void()>& work) {
  if (status_) status_->busy();
  try {
    work();
    if (status_) status_->idle();
    return true;
  } catch (const Error& e) {
    drop(topic, sequence, frame, e);
    return false;
  }
}

void SampleGuard::drop(const std::string& topic, const std::string& sequence, std::uint32_t frame,
                       const std::exception& error) {
  ++dropped_;
  if (status_) status_->dropped(topic + " (sequence " + sequence + ", frame " + std::to_string(frame) + "): " + error.what());
  spdlog::error("{}: sample of {} (sequence {}, frame {}) dropped: {} [{} dropped so far]", service_, topic, sequence,
                frame, error.what(), dropped_);
}

}  // namespace pls4d::service
