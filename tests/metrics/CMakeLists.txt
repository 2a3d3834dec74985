pls4d_add_test(metrics_test LABEL unit
  SOURCES lstq_test.cpp panoptic_mots_test.cpp evaluator_test.cpp sequence_scorer_test.cpp
  LIBS pls4d::metrics)

pls4d_add_test(metrics_realdata_test LABEL realdata
  SOURCES realdata_test.cpp
  LIBS pls4d::metrics pls4d::kitti)

# Runs the built CLI; the binary's path comes from CMake.
pls4d_add_test(metrics_eval_cli_test LABEL integration
  SOURCES eval_cli_test.cpp
  LIBS pls4d::metrics pls4d::kitti nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(metrics_eval_cli_test PRIVATE PLS4D_CLI_PATH="$<TARGET_FILE:pls4d>")
add_dependencies(metrics_eval_cli_test pls4d)
