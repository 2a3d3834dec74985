pls4d_add_library(alignment
  SOURCES
    src/pose_check.cpp
    src/pose_table.cpp
    src/transform_scan.cpp
    src/aligner.cpp
    src/alignment_options.cpp
  DEPS pls4d::core Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp spdlog::spdlog)
