#pragma once
#include <chrono>
#include <cstdint>

namespace pls4d::transport::detail {

// Blocks on a waitset until the writer's (publication) or reader's (subscription) matched
// count reaches n; false on timeout. Discovery is asynchronous, so tests and tools wait here.
bool waitForMatched(std::int32_t entity, bool publication, int n, std::chrono::milliseconds timeout);
int matchedCount(std::int32_t entity, bool publication);

}  // namespace pls4d::transport::detail
