pls4d_add_library(volume
  SOURCES
    src/grid_subsample.cpp
    src/weighted_sampling.cpp
    src/label_transfer.cpp
    src/fallback_predictions.cpp
    src/objectness_target.cpp
    src/volume_options.cpp
    src/volume.cpp
    src/volume_builder.cpp
    src/sensor_height.cpp
  DEPS pls4d::core pls4d::alignment
  PRIVATE_DEPS yaml-cpp spdlog::spdlog nanoflann::nanoflann)

if(PLS4D_BUILD_BENCHMARKS)
  add_executable(bench_volume bench/bench_volume.cpp)
  target_link_libraries(bench_volume PRIVATE pls4d::volume nlohmann_json::nlohmann_json spdlog::spdlog pls4d_warnings)
  target_compile_definitions(bench_volume PRIVATE PLS4D_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  # Real frames need the kitti readers; without them the benchmark runs on generated scans.
  if(TARGET pls4d_kitti)
    target_link_libraries(bench_volume PRIVATE pls4d::kitti)
    target_compile_definitions(bench_volume PRIVATE PLS4D_VOLUME_HAVE_KITTI)
  endif()
endif()
