#include "pls4d/transport/reader.hpp"

#include <algorithm>

#include <dds/dds.h>

#include "convert.hpp"
#include "dds_qos.hpp"
#include "match_wait.hpp"
#include "message_list.hpp"
#include "pls4d/core/error.hpp"
#include "pls4d/transport/dds_error.hpp"

namespace pls4d::transport {
namespace {

constexpr std::size_t kMaxBatch = 256;

// Returns a loan on every exit path, conversion errors included.
struct LoanGuard {
  dds_entity_t reader;
  void** samples;
  int32_t count;
  ~LoanGuard() {
    if (count > 0) (void)dds_return_loan(reader, samples, count);
  }
};

// Takes or reads (`op`: dds_take or dds_read) up to `max` samples on loan and hands each one with
// data, schema-checked and converted, to visit(M&&, info); the loan goes back on every path.
// samples[0] == nullptr: Cyclone lends its buffers. It keeps one loan per reader and fills as
// many pointers as that loan is long (measured: a take(1) after a take(16) wrote 16), so the
// pointer array always has room for the largest batch.
template <typename M, typename Op, typename Visit>
void forEachLoaned(dds_entity_t reader, const std::string& topic, Op op, const char* what, std::size_t max,
                   Visit visit) {
  using Idl = typename detail::IdlTraits<M>::Idl;
  if (max == 0) return;
  std::vector<void*> samples(kMaxBatch, nullptr);
  std::vector<dds_sample_info_t> infos(kMaxBatch);
  const auto batch = static_cast<uint32_t>(std::min<std::size_t>(max, kMaxBatch));
  const auto n = checkDds(op(reader, samples.data(), infos.data(), kMaxBatch, batch), topic, what);
  LoanGuard guard{reader, samples.data(), n};
  for (int32_t i = 0; i < n; ++i) {
    const auto& info = infos[static_cast<std::size_t>(i)];
    if (!info.valid_data) continue;  // dispose/unregister notices
    const auto& sample = *static_cast<const Idl*>(samples[static_cast<std::size_t>(i)]);
    detail::checkSchemaVersion(sample, topic);
    M m;
    detail::fromIdl(sample, m, topic);
    visit(std::move(m), info);
  }
}

}  // namespace

template <typename M>
Reader<M>::Reader(const Topic<M>& topic, const QosProfile& qos, const std::string& partition)
    : topic_name_(topic.name()) {
  const auto sqos = detail::makePartitionQos(partition);
  subscriber_ = Entity(checkDds(dds_create_subscriber(topic.participant(), sqos.get(), nullptr), topic_name_,
                                "dds_create_subscriber (partition '" + partition + "')"));
  const auto rqos = detail::makeEntityQos(qos);
  reader_ = checkDds(dds_create_reader(subscriber_.handle(), topic.handle(), rqos.get(), nullptr), topic_name_,
                     "dds_create_reader");
  checkDds(dds_set_status_mask(reader_, DDS_SUBSCRIPTION_MATCHED_STATUS), topic_name_, "dds_set_status_mask");
  condition_ = checkDds(dds_create_readcondition(reader_, DDS_ANY_STATE), topic_name_, "dds_create_readcondition");
}

template <typename M>
std::vector<M> Reader<M>::take(std::size_t max) {
  std::vector<M> out;
  forEachLoaned<M>(reader_, topic_name_, dds_take, "dds_take", max,
                   [&](M&& m, const dds_sample_info_t&) { out.push_back(std::move(m)); });
  return out;
}

template <typename M>
std::optional<M> Reader<M>::takeOne() {
  auto v = take(1);
  if (v.empty()) return std::nullopt;
  return std::move(v.front());
}

template <typename M>
std::vector<InstanceSample<M>> Reader<M>::readInstances() {
  std::vector<InstanceSample<M>> out;
  forEachLoaned<M>(reader_, topic_name_, dds_read, "dds_read", kMaxBatch, [&](M&& m, const dds_sample_info_t& info) {
    out.push_back({std::move(m), info.instance_state == DDS_IST_ALIVE});
  });
  return out;
}

template <typename M>
int Reader<M>::matchedWriters() const {
  return detail::matchedCount(reader_, false);
}

template <typename M>
bool Reader<M>::waitForWriters(int n, std::chrono::milliseconds timeout) const {
  return detail::waitForMatched(reader_, false, n, timeout);
}

#define PLS4D_INSTANTIATE(M) template class Reader<M>;
PLS4D_TRANSPORT_FOR_EACH_MESSAGE(PLS4D_INSTANTIATE)
#undef PLS4D_INSTANTIATE

}  // namespace pls4d::transport
