# inference: pls4d/volume (+ pls4d/ground_truth for the oracle) -> pls4d/network_output.
# The only service that runs the network, so the only one that links LibTorch.
add_executable(inference main.cpp)
target_link_libraries(inference PRIVATE pls4d::stage_messages pls4d::service_common pls4d::network_backend pls4d_warnings)
pls4d_torch_target(inference)
