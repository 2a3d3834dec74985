#pragma once
#include <chrono>
#include <string>

#include "pls4d/transport/entity.hpp"
#include "pls4d/transport/qos.hpp"
#include "pls4d/transport/topic.hpp"

namespace pls4d::transport {

// A typed writer on its own publisher in `partition` (by convention the sensor id; empty =
// default partition). With a reliable KEEP_ALL profile write() blocks while readers are full
// (backpressure) and throws Error(kTransport) after max_blocking_time_ms.
template <typename M>
class Writer {
 public:
  Writer(const Topic<M>& topic, const QosProfile& qos, const std::string& partition = "");
  // Publishes without an intermediate copy: the IDL sequences borrow m's vectors.
  void write(const M& m);
  // Number of readers currently matched.
  int matchedReaders() const;
  // Waits until at least n readers match; false on timeout.
  bool waitForReaders(int n, std::chrono::milliseconds timeout) const;
  const std::string& topicName() const { return topic_name_; }

 private:
  std::string topic_name_;
  Entity publisher_;
  std::int32_t writer_ = 0;  // child of publisher_
};

}  // namespace pls4d::transport
