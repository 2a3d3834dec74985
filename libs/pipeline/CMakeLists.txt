pls4d_add_library(pipeline
  SOURCES
    src/pipeline_options.cpp
    src/volume_stage.cpp
    src/inference_backend.cpp
    src/track_stage.cpp
    src/pipeline.cpp
  DEPS pls4d::kitti pls4d::alignment pls4d::volume pls4d::model pls4d::clustering pls4d::tracking pls4d::core
  PRIVATE_DEPS yaml-cpp spdlog::spdlog)
