pls4d_add_library(clustering
  SOURCES
    src/clustering_options.cpp
    src/cluster_input.cpp
    src/membership.cpp
    src/clusterer.cpp
    src/oracle_outputs.cpp
  DEPS pls4d::core Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp nanoflann::nanoflann spdlog::spdlog)
