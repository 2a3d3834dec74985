# pls4d: the command-line tool. Two binaries so that only the network's subcommands load
# LibTorch: `pls4d` (synth, eval) and `pls4d-network` (train, run), which `pls4d train|run`
# executes. One file per subcommand.
add_library(pls4d_cli_common STATIC run_commands.cpp)
target_link_libraries(pls4d_cli_common PUBLIC pls4d::core CLI11::CLI11 spdlog::spdlog PRIVATE pls4d_warnings)

add_executable(pls4d main.cpp synth_command.cpp eval_command.cpp)
target_link_libraries(pls4d PRIVATE pls4d_cli_common pls4d::synth pls4d::metrics pls4d::kitti pls4d_warnings)

add_executable(pls4d-network network_main.cpp train_command.cpp run_command.cpp)
target_link_libraries(pls4d-network PRIVATE pls4d_cli_common pls4d::model_train pls4d::network_backend pls4d::metrics
  nlohmann_json::nlohmann_json pls4d_warnings)
pls4d_torch_target(pls4d-network)
# `pls4d train|run` needs pls4d-network beside it.
add_dependencies(pls4d pls4d-network)
