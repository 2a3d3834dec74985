pls4d_add_library(synth
  SOURCES
    src/synth_options.cpp
    src/primitive.cpp
    src/road.cpp
    src/scene.cpp
    src/ray_grid.cpp
    src/lidar.cpp
    src/summary.cpp
    src/generator.cpp
  DEPS pls4d::core pls4d::kitti Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp spdlog::spdlog Threads::Threads)

if(PLS4D_BUILD_BENCHMARKS)
  add_executable(bench_synth bench/bench_synth.cpp)
  target_link_libraries(bench_synth PRIVATE pls4d::synth nlohmann_json::nlohmann_json CLI11::CLI11 spdlog::spdlog pls4d_warnings)
endif()
