# scan_ingest: replays SemanticKITTI-layout sequences onto pls4d/raw_scan (+ ground truth).
add_executable(scan_ingest main.cpp ingest_options.cpp replay_window.cpp replay_start.cpp)
target_link_libraries(scan_ingest PRIVATE pls4d::service_common pls4d::kitti pls4d::interop yaml-cpp pls4d_warnings)
