# pls4d::service_common: what every service main shares (signals, waitset loop, options,
# logging, per-stage timing). Services only; libraries never link it.
add_library(pls4d_service_common STATIC
  src/logging.cpp
  src/main_loop.cpp
  src/sample_guard.cpp
  src/options.cpp
  src/shutdown.cpp
  src/stage_timer.cpp
  src/cpu_meter.cpp
  src/service_node.cpp
  src/frame_log.cpp
  src/frame_order.cpp
  src/status_reporter.cpp
  src/heap_release.cpp
  src/health.cpp)
add_library(pls4d::service_common ALIAS pls4d_service_common)
target_include_directories(pls4d_service_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pls4d_service_common
  PUBLIC pls4d::transport CLI11::CLI11 spdlog::spdlog Threads::Threads
  PRIVATE yaml-cpp pls4d_warnings)

# pls4d::stage_messages (stage_messages/): the message mapping of the four stage services.
add_subdirectory(stage_messages)
