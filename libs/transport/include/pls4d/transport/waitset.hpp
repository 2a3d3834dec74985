#pragma once
#include <chrono>
#include <cstdint>

#include "pls4d/transport/entity.hpp"
#include "pls4d/transport/participant.hpp"
#include "pls4d/transport/reader.hpp"

namespace pls4d::transport {

// A DDS waitset with a guard condition for shutdown: wait() returns when a reader has data,
// when requestShutdown() was called (from any thread) or on timeout.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  template <typename M>
  void attach(const Reader<M>& reader) {
    attachCondition(reader.readCondition());
  }
  void attachCondition(std::int32_t condition);
  // Number of triggered conditions (the guard included); 0 on timeout.
  int wait(std::chrono::nanoseconds timeout);
  void requestShutdown();
  bool shutdownRequested() const;

 private:
  Entity waitset_;
  Entity guard_;
};

}  // namespace pls4d::transport
