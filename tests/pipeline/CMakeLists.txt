pls4d_add_test(pipeline_test LABEL unit
  SOURCES pipeline_options_test.cpp class_prior_test.cpp volume_stage_test.cpp feedback_wait_test.cpp ground_truth_buffer_test.cpp
    network_input_test.cpp
  LIBS pls4d::pipeline)
pls4d_add_test(pipeline_oracle_test LABEL integration TIMEOUT 600
  SOURCES pipeline_oracle_test.cpp
  LIBS pls4d::pipeline pls4d::synth pls4d::metrics)
