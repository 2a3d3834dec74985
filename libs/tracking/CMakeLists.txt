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
