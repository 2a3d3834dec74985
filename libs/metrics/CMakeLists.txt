pls4d_add_library(metrics
  SOURCES
    src/class_set.cpp
    src/label_pair_table.cpp
    src/semantic_confusion.cpp
    src/lstq.cpp
    src/panoptic_quality.cpp
    src/mots.cpp
    src/evaluator.cpp
    src/metrics_options.cpp
    src/report.cpp
    src/sequence_scorer.cpp
  DEPS pls4d::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS yaml-cpp)

if(PLS4D_BUILD_BENCHMARKS)
  add_executable(bench_metrics bench/bench_metrics.cpp)
  target_link_libraries(bench_metrics PRIVATE pls4d::metrics CLI11::CLI11 pls4d_warnings)
endif()
