add_executable(pls4d main.cpp)
target_link_libraries(pls4d PRIVATE pls4d::core CLI11::CLI11 spdlog::spdlog pls4d_warnings)
target_sources(pls4d PRIVATE eval_command.cpp)
target_link_libraries(pls4d PRIVATE pls4d::metrics pls4d::kitti)
