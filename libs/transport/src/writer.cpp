#include "pls4d/transport/writer.hpp"

#include <dds/dds.h>

#include "convert.hpp"
#include "dds_qos.hpp"
#include "match_wait.hpp"
#include "message_list.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/transport/dds_error.hpp"

namespace pls4d::transport {

template <typename M>
Writer<M>::Writer(const Topic<M>& topic, const QosProfile& qos, const std::string& partition)
    : topic_name_(topic.name()) {
  const auto pqos = detail::makePartitionQos(partition);
  publisher_ = Entity(checkDds(dds_create_publisher(topic.participant(), pqos.get(), nullptr), topic_name_,
                               "dds_create_publisher (partition '" + partition + "')"));
  const auto wqos = detail::makeEntityQos(qos);
  writer_ = checkDds(dds_create_writer(publisher_.handle(), topic.handle(), wqos.get(), nullptr), topic_name_,
                     "dds_create_writer");
  checkDds(dds_set_status_mask(writer_, DDS_PUBLICATION_MATCHED_STATUS), topic_name_, "dds_set_status_mask");
}

template <typename M>
void Writer<M>::write(const M& m) {
  typename detail::IdlTraits<M>::Idl sample{};
  detail::Scratch scratch;
  detail::toIdl(m, sample, scratch);
  const dds_return_t rc = dds_write(writer_, &sample);
  if (rc == DDS_RETCODE_TIMEOUT)
    throw Error(ErrorCode::kTransport, topic_name_,
                "dds_write blocked longer than max_blocking_time_ms: a reader is not keeping up "
                "(raise the limit in config/qos.yaml or speed up the consumer)");
  checkDds(rc, topic_name_, "dds_write");
}

template <typename M>
int Writer<M>::matchedReaders() const {
  return detail::matchedCount(writer_, true);
}

template <typename M>
bool Writer<M>::waitForReaders(int n, std::chrono::milliseconds timeout) const {
  return detail::waitForMatched(writer_, true, n, timeout);
}

#define PLS4D_INSTANTIATE(M) template class Writer<M>;
PLS4D_TRANSPORT_FOR_EACH_MESSAGE(PLS4D_INSTANTIATE)
#undef PLS4D_INSTANTIATE

}  // namespace pls4d::transport
