pls4d_add_library(tracking
  SOURCES
    src/tracking_options.cpp
    src/hungarian.cpp
    src/tracker_output.cpp
    src/volume_association_tracker.cpp
    src/kalman_tracker.cpp
    src/create_tracker.cpp
  DEPS pls4d::core Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp spdlog::spdlog)

# bench_cluster_track: clustering + association of a tau = 4 volume (not a ctest test).
if(PLS4D_BUILD_BENCHMARKS)
  add_executable(bench_cluster_track bench/bench_cluster_track.cpp)
  target_link_libraries(bench_cluster_track PRIVATE pls4d::tracking pls4d::clustering CLI11::CLI11 nlohmann_json::nlohmann_json pls4d_warnings)
endif()
