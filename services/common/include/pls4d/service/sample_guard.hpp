#pragma once
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>

namespace pls4d::service {

class StatusReporter;

// Bad input must not stop a service: SampleGuard runs the work for one received sample and,
// when it throws pls4d::Error (a malformed sample, sizes that disagree, a schema mismatch), logs
// the topic, sequence, frame and reason, counts the sample as dropped and lets the service go on
// with the next one. Any other exception is a bug and propagates. With a StatusReporter, each
// sample is reported busy while it runs, then done or dropped (with its reason).
class SampleGuard {
 public:
  explicit SampleGuard(std::string service, StatusReporter* status = nullptr)
      : service_(std::move(service)), status_(status) {}

  // Returns true when `work` completed, false when the sample was dropped. `sequence` is a copy:
  // the work may move the sample's header.
  bool run(const std::string& topic, std::string sequence, std::uint32_t frame, const std::function<void()>& work);

  // For loops that catch themselves: logs and counts one dropped sample.
  void drop(const std::string& topic, const std::string& sequence, std::uint32_t frame, const std::exception& error);

  std::size_t dropped() const { return dropped_; }

 private:
  std::string service_;
  StatusReporter* status_;
  std::size_t dropped_ = 0;
};

}  // namespace pls4d::service
