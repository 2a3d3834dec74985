pls4d_add_test(pipeline_test LABEL unit
  SOURCES pipeline_options_test.cpp volume_stage_test.cpp feedback_wait_test.cpp ground_truth_buffer_test.cpp
  LIBS pls4d::pipeline)
pls4d_add_test(pipeline_oracle_test LABEL integration TIMEOUT 600
  SOURCES pipeline_oracle_test.cpp
  LIBS pls4d::pipeline pls4d::synth pls4d::metrics)
# The per-head oracles run the shipped network (LibTorch).
if(TARGET pls4d_network_backend)
  pls4d_add_test(oracle_head_backend_test LABEL unit
    SOURCES oracle_head_backend_test.cpp
    LIBS pls4d::network_backend)
  pls4d_torch_target(oracle_head_backend_test)
endif()
