pls4d_add_test(service_common_test LABEL unit
  SOURCES options_test.cpp stage_timer_test.cpp shutdown_test.cpp sample_guard_test.cpp frame_log_test.cpp
    frame_order_test.cpp frame_join_test.cpp
    health_test.cpp heap_release_test.cpp cpu_meter_test.cpp
  LIBS pls4d::service_common pls4d::testing)

# The main loop and the stage publisher need DDS: loopback config only, test domain 17.
add_executable(service_loop_test main_loop_test.cpp stage_publisher_test.cpp status_reporter_test.cpp)
target_link_libraries(service_loop_test PRIVATE pls4d::service_common pls4d::testing GTest::gtest_main pls4d_warnings)
gtest_discover_tests(service_loop_test
  PROPERTIES LABELS integration TIMEOUT 60
  ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds.xml"
  DISCOVERY_TIMEOUT 60)
