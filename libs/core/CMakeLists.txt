pls4d_add_library(core
  SOURCES
    src/error.cpp
    src/label_config.cpp
    src/point_cloud.cpp
    src/paths.cpp
    src/atomic_file.cpp
  # yaml-cpp is public: pls4d/core/yaml_section.hpp is the shared strict YAML reader.
  DEPS Eigen3::Eigen spdlog::spdlog yaml-cpp)
target_compile_definitions(pls4d_core PRIVATE PLS4D_DEFAULT_CONFIG_DIR="${PLS4D_CONFIG_DIR}")
