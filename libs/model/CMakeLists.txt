# libs/model: the only library that uses LibTorch (KPConv operator, point pyramid, network).
find_package(Torch REQUIRED)

pls4d_add_library(model
  SOURCES
    src/runtime.cpp
    src/kpconv_op.cpp
    src/kernel_points.cpp
    src/point_pyramid.cpp
    src/grid_subsample.cpp
    src/architecture.cpp src/blocks.cpp src/network.cpp src/losses.cpp src/checkpoint.cpp src/inference.cpp src/train_config.cpp
  DEPS pls4d::core Eigen3::Eigen torch
  PRIVATE_DEPS nanoflann::nanoflann yaml-cpp spdlog::spdlog Threads::Threads)

# Each TU with <torch/torch.h> costs 18-25 s and ~1 GB; the PCH is built once (environment notes).
target_precompile_headers(pls4d_model PRIVATE <torch/torch.h>)
# Torch-free sources skip the PCH so they compile in seconds.
set_source_files_properties(
    src/kernel_points.cpp src/point_pyramid.cpp src/grid_subsample.cpp
    src/architecture.cpp src/train_config.cpp
  PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

if(PLS4D_BUILD_BENCHMARKS)
  add_executable(bench_kpconv bench/bench_kpconv.cpp)
  target_link_libraries(bench_kpconv PRIVATE pls4d::model nlohmann_json::nlohmann_json pls4d_warnings)
  target_precompile_headers(bench_kpconv REUSE_FROM pls4d_model)
endif()
