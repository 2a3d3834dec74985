# libs/model: the network. Only pls4d::model and pls4d::model_train link LibTorch; the three
# torch-free targets below let the pipeline, the services and their tests hold network inputs
# and outputs, read model configurations and build point pyramids without loading it.

# The network's input and output structs (header only).
add_library(pls4d_model_io INTERFACE)
add_library(pls4d::model_io ALIAS pls4d_model_io)
target_include_directories(pls4d_model_io INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/io/include)

# Architecture and training configuration files (YAML), and the training log read back.
pls4d_add_library(model_config
  SOURCES src/architecture.cpp src/train_config.cpp src/training_log.cpp src/class_weights.cpp
  DEPS pls4d::core
  PRIVATE_DEPS pls4d::model_io yaml-cpp nlohmann_json::nlohmann_json)

# Kernel points, the point pyramid (subsampling, neighbourhoods, pools) of every layer, the
# training crops' augmentation and what their past scans are sampled by.
pls4d_add_library(model_geometry
  SOURCES src/kernel_points.cpp src/point_pyramid.cpp src/cell_grid.cpp src/augmentation.cpp src/copy_paste.cpp
    src/own_predictions.cpp src/scene_mix.cpp
  DEPS pls4d::core pls4d::model_config pls4d::volume Eigen3::Eigen
  PRIVATE_DEPS nanoflann::nanoflann Threads::Threads)

find_package(Torch REQUIRED)
# oneDNN (libdnnl, which LibTorch already loads): the KPConv operator's block GEMMs (src/block_gemm.hpp).
find_package(dnnl CONFIG REQUIRED)
# at::parallel_for is a header template around "#pragma omp parallel": without -fopenmp in our
# own sources it runs on one thread (KPConvOpTest.RunsItsLoopsOnAllThreads checks it).
find_package(OpenMP REQUIRED)
# Imported targets are local to this folder; code elsewhere (pipeline, services) links
# pls4d::model and so needs to see them: make them global.
foreach(t torch torch_library torch_cpu torch_cpu_library c10 gflags glog::glog caffe2::Threads)
  if(TARGET ${t})
    get_target_property(imported ${t} IMPORTED)
    if(imported)
      set_target_properties(${t} PROPERTIES IMPORTED_GLOBAL TRUE)
    endif()
  endif()
endforeach()

pls4d_add_library(model
  SOURCES
    src/runtime.cpp src/blas_kernels.cpp
    src/kpconv_op.cpp src/block_gemm.cpp
    src/blocks.cpp src/network.cpp src/losses.cpp src/checkpoint.cpp src/child_process_read.cpp src/inference.cpp
  DEPS pls4d::model_io pls4d::model_config pls4d::model_geometry pls4d::core Eigen3::Eigen torch
  PRIVATE_DEPS OpenMP::OpenMP_CXX DNNL::dnnl pls4d::volume nanoflann::nanoflann yaml-cpp spdlog::spdlog Threads::Threads)

# Each TU with <torch/torch.h> costs 18-25 s and ~1 GB; the PCH is built once.
target_precompile_headers(pls4d_model PRIVATE <torch/torch.h>)
pls4d_torch_target(pls4d_model)
# Torch-free sources skip the PCH so they compile in seconds.
set_source_files_properties(src/blas_kernels.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

if(PLS4D_BUILD_BENCHMARKS)
  add_executable(bench_pyramid bench/bench_pyramid.cpp)  # torch-free
  target_link_libraries(bench_pyramid PRIVATE pls4d::model_geometry pls4d::model_config pls4d::model_io pls4d::kitti
    CLI11::CLI11 nlohmann_json::nlohmann_json pls4d_warnings)
  target_include_directories(bench_pyramid PRIVATE src)  # the cell grid's two inner loops
  target_compile_definitions(bench_pyramid PRIVATE PLS4D_MINI_DATASET_DIR="${PROJECT_SOURCE_DIR}/../shared/data/semantickitti-mini")
  add_executable(bench_kpconv bench/bench_kpconv.cpp)
  target_link_libraries(bench_kpconv PRIVATE pls4d::model nlohmann_json::nlohmann_json pls4d_warnings)
  target_precompile_headers(bench_kpconv PRIVATE <torch/torch.h>)  # own PCH: executables are -fPIE
  add_executable(bench_network bench/bench_network.cpp)
  target_link_libraries(bench_network PRIVATE pls4d::model pls4d::kitti CLI11::CLI11 nlohmann_json::nlohmann_json pls4d_warnings)
  target_precompile_headers(bench_network REUSE_FROM bench_kpconv)
  pls4d_torch_target(bench_kpconv bench_network)
  target_compile_definitions(bench_network PRIVATE PLS4D_MINI_DATASET_DIR="${PROJECT_SOURCE_DIR}/../shared/data/semantickitti-mini")
endif()

# The trainer needs the data libraries (kitti, volume, metrics); a target of its own keeps them
# out of pls4d::model, so the inference side stays light.
if(TARGET pls4d_volume AND TARGET pls4d_kitti AND TARGET pls4d_metrics AND TARGET pls4d_clustering)
  add_library(pls4d_model_train STATIC src/trainer.cpp)
  add_library(pls4d::model_train ALIAS pls4d_model_train)
  target_link_libraries(pls4d_model_train PUBLIC pls4d::model
    PRIVATE pls4d::kitti pls4d::volume pls4d::alignment pls4d::metrics pls4d::clustering nlohmann_json::nlohmann_json spdlog::spdlog
    OpenMP::OpenMP_CXX pls4d_warnings)  # OpenMP: the flags of the PCH it reuses
  target_precompile_headers(pls4d_model_train REUSE_FROM pls4d_model)
  pls4d_torch_target(pls4d_model_train)
endif()
