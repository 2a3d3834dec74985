#pragma once
#include <chrono>
#include <functional>

#include "pls4d/service/shutdown.hpp"
#include "pls4d/transport/waitset.hpp"

namespace pls4d::service {

// The waitset main loop: wires the watcher to the waitset's guard condition, then calls
// on_wake after every wake-up (data or timeout) until shutdown. on_wake returns false to stop.
// Returns the exit code: 0 after a shutdown or stop, 2 after a pls4d::Error (logged).
int runMainLoop(ShutdownWatcher& shutdown, transport::WaitSet& waitset, const std::function<bool()>& on_wake,
                std::chrono::milliseconds wake_period = std::chrono::milliseconds(500));

}  // namespace pls4d::service
