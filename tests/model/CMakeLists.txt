# libs/model tests. kpconv_op_test builds the <torch/torch.h> PCH for test executables (the
# library's is -fPIC, executables are -fPIE); other torch tests here: REUSE_FROM kpconv_op_test.
pls4d_add_test(kpconv_op_test LABEL unit SOURCES kpconv_op_test.cpp LIBS pls4d::model)
target_precompile_headers(kpconv_op_test PRIVATE <torch/torch.h>)
pls4d_add_test(kpconv_pyramid_test LABEL unit SOURCES kpconv_pyramid_test.cpp kpconv_kernel_points_test.cpp augmentation_test.cpp copy_paste_test.cpp
  own_predictions_test.cpp scene_mix_test.cpp
  LIBS pls4d::model_geometry)
# The cell grid is the pyramid's private neighbour search (libs/model/src).
pls4d_add_test(cell_grid_test LABEL unit SOURCES cell_grid_test.cpp LIBS pls4d::model_geometry)
target_include_directories(cell_grid_test PRIVATE ${PROJECT_SOURCE_DIR}/libs/model/src)
pls4d_add_test(blas_kernels_test LABEL unit SOURCES blas_kernels_test.cpp LIBS pls4d::model)
pls4d_add_test(network_config_test LABEL unit SOURCES network_config_test.cpp training_log_test.cpp
  LIBS pls4d::model_config pls4d::testing)
pls4d_add_test(network_model_test LABEL unit SOURCES network_model_test.cpp LIBS pls4d::model)
target_precompile_headers(network_model_test REUSE_FROM kpconv_op_test)
pls4d_add_test(network_overfit_test LABEL unit SOURCES network_overfit_test.cpp LIBS pls4d::model)
target_precompile_headers(network_overfit_test REUSE_FROM kpconv_op_test)
pls4d_add_test(network_trainer_test LABEL realdata SOURCES network_trainer_test.cpp LIBS pls4d::model_train nlohmann_json::nlohmann_json)
pls4d_torch_target(kpconv_op_test blas_kernels_test network_model_test network_overfit_test network_trainer_test)
# The per-head oracles (oracle:semantic, ...) run the shipped network through pls4d::network_backend.
if(TARGET pls4d_network_backend)
  pls4d_add_test(oracle_head_backend_test LABEL unit SOURCES oracle_head_backend_test.cpp LIBS pls4d::network_backend)
  pls4d_torch_target(oracle_head_backend_test)
endif()
