# pls4d: the command-line tool. Three binaries so that only the network's subcommands load
# LibTorch and only export loads PCL's I/O (VTK, about 67 libraries): `pls4d` (synth, eval,
# render), `pls4d-network` (train, run) and `pls4d-pcl` (export), which
# `pls4d train|run|export` executes. `pls4d status` reads DDS (pls4d::service_common). One file per subcommand.
add_library(pls4d_cli_common STATIC run_commands.cpp sequence_list.cpp)
target_link_libraries(pls4d_cli_common PUBLIC pls4d::core CLI11::CLI11 spdlog::spdlog PRIVATE pls4d_warnings)

add_executable(pls4d main.cpp synth_command.cpp eval_command.cpp render_command.cpp plot_training_command.cpp
  status_command.cpp)
target_link_libraries(pls4d PRIVATE pls4d_cli_common pls4d::synth pls4d::metrics pls4d::kitti pls4d::render
  pls4d::model_config
  pls4d::service_common nlohmann_json::nlohmann_json pls4d_warnings)

add_executable(pls4d-network network_main.cpp train_command.cpp run_command.cpp public_output_sink.cpp)
target_link_libraries(pls4d-network PRIVATE pls4d_cli_common pls4d::model_train pls4d::network_backend pls4d::metrics
  pls4d::interop pls4d::transport
  nlohmann_json::nlohmann_json pls4d_warnings)
pls4d_torch_target(pls4d-network)

find_package(PCL 1.13 REQUIRED QUIET COMPONENTS common io)
add_executable(pls4d-pcl pcl_main.cpp export_command.cpp)
target_link_libraries(pls4d-pcl PRIVATE pls4d_cli_common pls4d::kitti pls4d::interop pcl_common pcl_io pls4d_warnings)

# `pls4d train|run|export` needs pls4d-network and pls4d-pcl beside it.
add_dependencies(pls4d pls4d-network pls4d-pcl)
