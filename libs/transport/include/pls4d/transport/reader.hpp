#pragma once
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "pls4d/transport/entity.hpp"
#include "pls4d/transport/qos.hpp"
#include "pls4d/transport/topic.hpp"

namespace pls4d::transport {

// A typed reader on its own subscriber in `partition`. take() uses loans (no copy into a
// temporary IDL sample) and converts to M. A sample whose header carries another schema
// version throws Error(kMismatch) naming the topic and both versions.
// The newest sample of one instance (one key), and whether a writer still holds it alive.
template <typename M>
struct InstanceSample {
  M message;
  // false: every writer is gone, deleted or lost (its liveliness or its participant's lease ran
  // out). Cyclone reports both as disposed, so a clean exit must say so in the data itself.
  bool alive = true;
};

template <typename M>
class Reader {
 public:
  Reader(const Topic<M>& topic, const QosProfile& qos, const std::string& partition = "");
  // Takes up to max (at most 64) samples (valid data only), oldest first.
  std::vector<M> take(std::size_t max = 16);
  std::optional<M> takeOne();
  // Reads (leaves in the reader) the samples of every instance, up to 256, with each one's
  // instance state: with keep_last 1, the newest sample per key (e.g. one status per worker).
  std::vector<InstanceSample<M>> readInstances();
  int matchedWriters() const;
  bool waitForWriters(int n, std::chrono::milliseconds timeout) const;
  // Read condition (any sample not yet taken) for WaitSet::attach.
  std::int32_t readCondition() const { return condition_; }
  const std::string& topicName() const { return topic_name_; }

 private:
  std::string topic_name_;
  Entity subscriber_;
  std::int32_t reader_ = 0;     // child of subscriber_
  std::int32_t condition_ = 0;  // child of reader_
};

}  // namespace pls4d::transport
