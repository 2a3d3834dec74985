# public_output: pls4d/raw_scan + pls4d/scan_pose + pls4d/labelled_scan -> rt/pls4d/labelled_points and
# rt/pls4d/instances (ROS 2-shaped, best effort), optionally an MCAP recording.
add_executable(public_output main.cpp)
target_link_libraries(public_output PRIVATE pls4d::stage_messages pls4d::service_common pls4d::interop pls4d_warnings)

if(PLS4D_BUILD_BENCHMARKS)
  add_executable(bench_public_output bench/bench_public_output.cpp)
  target_link_libraries(bench_public_output PRIVATE pls4d::transport CLI11::CLI11 nlohmann_json::nlohmann_json
    pls4d_warnings)
  target_compile_definitions(bench_public_output PRIVATE PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
