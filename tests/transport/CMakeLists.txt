# DDS tests run only on loopback with the shipped config; each test uses unique topic names
# (pid + counter) so parallel ctest runs never see each other.
set(PLS4D_TRANSPORT_TEST_ENV "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds.xml")

pls4d_add_test(transport_unit_test LABEL unit
  SOURCES qos_test.cpp environment_test.cpp
  LIBS pls4d::transport)

add_executable(transport_dds_test round_trip_test.cpp backpressure_test.cpp partition_test.cpp
  schema_test.cpp dds_error_test.cpp ros_output_test.cpp durability_test.cpp instance_state_test.cpp test_topics.cpp)
# ros_output_test reads the wire bytes with Cyclone's own C API and the generated ROS types.
target_link_libraries(transport_dds_test PRIVATE pls4d::transport pls4d::interop pls4d::labelled_points_idl
  CycloneDDS::ddsc pls4d::testing GTest::gtest_main pls4d_warnings)
target_compile_definitions(transport_dds_test PRIVATE PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PLS4D_FLOOD_PEER="$<TARGET_FILE:transport_flood_peer>")
# The second process of BackpressureTest's full-reader test.
add_executable(transport_flood_peer flood_peer.cpp)
target_link_libraries(transport_flood_peer PRIVATE pls4d::transport pls4d_warnings)
add_dependencies(transport_dds_test transport_flood_peer)
gtest_discover_tests(transport_dds_test
  PROPERTIES LABELS integration TIMEOUT 120 ENVIRONMENT "${PLS4D_TRANSPORT_TEST_ENV}"
  DISCOVERY_TIMEOUT 60)
