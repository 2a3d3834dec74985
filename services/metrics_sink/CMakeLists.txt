# metrics_sink: pls4d/labelled_scan + pls4d/ground_truth + pls4d/stage_timing -> running
# metrics (pls4d/metrics), per-sequence reports, SemanticKITTI prediction files.
add_executable(metrics_sink main.cpp stage_latency.cpp sequence_reports.cpp frame_ledger.cpp frame_set.cpp latency_histogram.cpp scored_inputs.cpp)
target_link_libraries(metrics_sink PRIVATE pls4d::stage_messages pls4d::service_common pls4d::metrics pls4d::kitti
  nlohmann_json::nlohmann_json pls4d_warnings)
