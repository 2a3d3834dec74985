#include "match_wait.hpp"

#include <dds/dds.h>

#include "pls4d/transport/dds_error.hpp"
#include "pls4d/transport/entity.hpp"

namespace pls4d::transport::detail {

int matchedCount(std::int32_t entity, bool publication) {
  if (publication) {
    dds_publication_matched_status_t st{};
    checkDds(dds_get_publication_matched_status(entity, &st), "writer", "dds_get_publication_matched_status");
    return static_cast<int>(st.current_count);
  }
  dds_subscription_matched_status_t st{};
  checkDds(dds_get_subscription_matched_status(entity, &st), "reader", "dds_get_subscription_matched_status");
  return static_cast<int>(st.current_count);
}

bool waitForMatched(std::int32_t entity, bool publication, int n, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const dds_entity_t participant = dds_get_participant(entity);
  Entity waitset(checkDds(dds_create_waitset(participant), "match", "dds_create_waitset"));
  checkDds(dds_waitset_attach(waitset.handle(), entity, entity), "match", "dds_waitset_attach");
  while (matchedCount(entity, publication) < n) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds(0)) return false;
    checkDds(dds_waitset_wait(waitset.handle(), nullptr, 0,
                              std::chrono::duration_cast<std::chrono::nanoseconds>(left).count()),
             "match", "dds_waitset_wait");
    // Reading the status resets the trigger so the next wait blocks again.
  }
  return true;
}

}  // namespace pls4d::transport::detail
