#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pls4d/service/heap_release.hpp"
#include "pls4d/service/options.hpp"
#include "pls4d/transport/participant.hpp"
#include "pls4d/transport/qos.hpp"
#include "pls4d/transport/reader.hpp"
#include "pls4d/transport/topic.hpp"
#include "pls4d/transport/waitset.hpp"
#include "pls4d/transport/writer.hpp"

namespace pls4d::service {

// The DDS wiring every service main needs: the transport environment, a participant on the
// common options' domain, topics by their key in config/qos.yaml with that topic's QoS profile,
// readers (attached to the node's waitset) and writers in the sensor's partition (the public
// outputs in the default one). The node owns
// every entity; they are deleted newest first, the waitset before them.
class ServiceNode {
 public:
  explicit ServiceNode(const CommonOptions& common);
  ~ServiceNode();
  ServiceNode(const ServiceNode&) = delete;
  ServiceNode& operator=(const ServiceNode&) = delete;

  template <typename M>
  transport::Reader<M>& reader(const std::string& topic_key) {
    auto& r = own<transport::Reader<M>>(topic<M>(topic_key), config_.topicProfile(topic_key), partition(topic_key));
    waitset_->attach(r);
    return r;
  }
  template <typename M>
  transport::Writer<M>& writer(const std::string& topic_key) {
    return own<transport::Writer<M>>(topic<M>(topic_key), config_.topicProfile(topic_key), partition(topic_key));
  }
  transport::WaitSet& waitset() { return *waitset_; }
  const CommonOptions& common() const { return common_; }

 private:
  struct Owned {
    virtual ~Owned() = default;
  };
  template <typename T>
  struct Box : Owned {
    template <typename... A>
    explicit Box(A&&... args) : value(std::forward<A>(args)...) {}
    T value;
  };
  template <typename T, typename... A>
  T& own(A&&... args) {
    auto box = std::make_unique<Box<T>>(std::forward<A>(args)...);
    T& value = box->value;
    owned_.push_back(std::move(box));
    return value;
  }
  // The sensor's partition, or the default one for topics outside it (qos.yaml partitioned: false).
  std::string partition(const std::string& key) const { return config_.topic(key).partitioned ? common_.sensor_id : ""; }
  template <typename M>
  const transport::Topic<M>& topic(const std::string& key) {
    return own<transport::Topic<M>>(*participant_, config_.topic(key).name);
  }

  CommonOptions common_;
  HeapRelease heap_release_;
  std::unique_ptr<transport::Participant> participant_;
  transport::TransportConfig config_;
  std::unique_ptr<transport::WaitSet> waitset_;
  std::vector<std::unique_ptr<Owned>> owned_;
};

}  // namespace pls4d::service
