#include "pls4d/service/main_loop.hpp"

#include <spdlog/spdlog.h>

#include "pls4d/core/error.hpp"

namespace pls4d::service {

int runMainLoop(ShutdownWatcher& shutdown, transport::WaitSet& waitset, const std::function<bool()>& on_wake,
                std::chrono::milliseconds wake_period) {
  shutdown.onShutdown([&waitset] { waitset.requestShutdown(); });
  try {
    while (!waitset.shutdownRequested()) {
      waitset.wait(wake_period);
      if (waitset.shutdownRequested()) break;
      if (!on_wake()) break;
    }
  } catch (const Error& e) {
    spdlog::error("{}", e.what());
    shutdown.onShutdown({});
    return 2;
  }
  shutdown.onShutdown({});  // the waitset dies with the caller's scope
  return 0;
}

}  // namespace pls4d::service
