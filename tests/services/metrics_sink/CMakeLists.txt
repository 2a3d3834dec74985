# metrics_sink's library logic (per-sequence reports, the frame ledger), compiled from the service's folder.
pls4d_add_test(metrics_sink_test LABEL unit
  SOURCES sequence_reports_test.cpp frame_ledger_test.cpp frame_set_test.cpp latency_histogram_test.cpp
          stage_latency_test.cpp
          ${PROJECT_SOURCE_DIR}/services/metrics_sink/sequence_reports.cpp
          ${PROJECT_SOURCE_DIR}/services/metrics_sink/frame_ledger.cpp
          ${PROJECT_SOURCE_DIR}/services/metrics_sink/stage_latency.cpp
          ${PROJECT_SOURCE_DIR}/services/metrics_sink/frame_set.cpp
          ${PROJECT_SOURCE_DIR}/services/metrics_sink/latency_histogram.cpp
  LIBS pls4d::metrics pls4d::transport nlohmann_json::nlohmann_json)
target_include_directories(metrics_sink_test PRIVATE ${PROJECT_SOURCE_DIR}/services/metrics_sink)
