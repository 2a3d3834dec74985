# pls4d::pipeline: the stage objects and the in-process chain, torch-free.
pls4d_add_library(pipeline
  SOURCES
    src/pipeline_options.cpp
    src/class_prior.cpp
    src/volume_stage.cpp
    src/inference_backend.cpp
    src/oracle_backend.cpp
    src/feedback_wait.cpp
    src/ground_truth_buffer.cpp
    src/scan_feedback.cpp
    src/track_stage.cpp
    src/pipeline.cpp
  DEPS pls4d::kitti pls4d::alignment pls4d::volume pls4d::model_io pls4d::clustering pls4d::tracking pls4d::core
  PRIVATE_DEPS yaml-cpp spdlog::spdlog)

# pls4d::network_backend: the trained network as an InferenceBackend. It links LibTorch, so only
# the binaries that run the network (pls4d-network, inference) link it.
add_library(pls4d_network_backend STATIC src/network_backend.cpp)
add_library(pls4d::network_backend ALIAS pls4d_network_backend)
target_link_libraries(pls4d_network_backend PUBLIC pls4d::pipeline pls4d::model PRIVATE pls4d_warnings)
