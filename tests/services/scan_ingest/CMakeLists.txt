pls4d_add_test(scan_ingest_options_test LABEL unit
  SOURCES ingest_options_test.cpp ${PROJECT_SOURCE_DIR}/services/scan_ingest/ingest_options.cpp
  LIBS pls4d::core yaml-cpp)
target_include_directories(scan_ingest_options_test PRIVATE ${PROJECT_SOURCE_DIR}/services/scan_ingest)
pls4d_add_test(scan_ingest_replay_window_test LABEL unit
  SOURCES replay_window_test.cpp ${PROJECT_SOURCE_DIR}/services/scan_ingest/replay_window.cpp
  LIBS pls4d::core)
target_include_directories(scan_ingest_replay_window_test PRIVATE ${PROJECT_SOURCE_DIR}/services/scan_ingest)
pls4d_add_test(scan_ingest_replay_start_test LABEL unit
  SOURCES replay_start_test.cpp ${PROJECT_SOURCE_DIR}/services/scan_ingest/replay_start.cpp
  LIBS pls4d::core)
target_include_directories(scan_ingest_replay_start_test PRIVATE ${PROJECT_SOURCE_DIR}/services/scan_ingest)
