pls4d_add_library(kitti
  SOURCES
    src/raw_file.cpp
    src/text_parsing.cpp
    src/scan_file.cpp
    src/label_file.cpp
    src/poses_file.cpp
    src/calib_file.cpp
    src/times_file.cpp
    src/frame_name.cpp
    src/sequence.cpp
    src/dataset.cpp
    src/prediction.cpp
  DEPS pls4d::core
  PRIVATE_DEPS spdlog::spdlog)

if(PLS4D_BUILD_BENCHMARKS)
  add_executable(bench_kitti_read bench/bench_kitti_read.cpp)
  target_link_libraries(bench_kitti_read PRIVATE pls4d::kitti CLI11::CLI11 nlohmann_json::nlohmann_json
                        pls4d_warnings)
  target_compile_definitions(bench_kitti_read PRIVATE
    PLS4D_MINI_DATASET_DIR="${PROJECT_SOURCE_DIR}/../shared/data/semantickitti-mini")
endif()
