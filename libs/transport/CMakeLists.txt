# pls4d::transport: the only code that calls dds_*. RAII wrappers, QoS profiles from
# config/qos.yaml, C++ <-> IDL conversions, start-up environment check.
find_package(CycloneDDS REQUIRED)
# Visible to idl/, tests and services, which are configured in other folders.
set_target_properties(CycloneDDS::ddsc PROPERTIES IMPORTED_GLOBAL TRUE)
pls4d_add_library(transport
  SOURCES
    src/convert.cpp
    src/convert_ros.cpp
    src/dds_error.cpp
    src/dds_qos.cpp
    src/entity.cpp
    src/environment.cpp
    src/match_wait.cpp
    src/participant.cpp
    src/qos.cpp
    src/reader.cpp
    src/topic.cpp
    src/waitset.cpp
    src/writer.cpp
  DEPS pls4d::core pls4d::interop
  PRIVATE_DEPS pls4d::idl pls4d::labelled_points_idl CycloneDDS::ddsc yaml-cpp spdlog::spdlog)

if(PLS4D_BUILD_BENCHMARKS)
  add_executable(bench_transport bench/bench_transport.cpp)
  target_link_libraries(bench_transport PRIVATE pls4d::transport CLI11::CLI11 nlohmann_json::nlohmann_json
    spdlog::spdlog pls4d_warnings)
endif()
