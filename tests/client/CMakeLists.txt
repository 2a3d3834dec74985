# The PCL client library (libs/client). DDS only on loopback with the shipped config; domains 41
# (install test), 42 (listener test) and 43 (listener and pipeline tests) are used by no other test.
if(TARGET pls4d_client)
  set(_client_test_env "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds.xml")
  add_library(pls4d_client_test_publisher STATIC test_publisher.cpp)
  target_link_libraries(pls4d_client_test_publisher PUBLIC pls4d_client_idl CycloneDDS::ddsc PRIVATE pls4d_warnings)

  add_executable(client_listener_test listener_test.cpp)
  target_link_libraries(client_listener_test PRIVATE pls4d_client::pls4d_client pls4d_client_test_publisher
    GTest::gtest_main pls4d_warnings)
  gtest_discover_tests(client_listener_test
    PROPERTIES LABELS integration TIMEOUT 60 ENVIRONMENT "${_client_test_env}"
    DISCOVERY_TIMEOUT 60)

  # Installs the component and builds the example out of the tree against it.
  add_executable(client_install_test install_test.cpp)
  target_link_libraries(client_install_test PRIVATE pls4d_client_test_publisher pls4d::testing GTest::gtest_main
    pls4d_warnings)
  target_compile_definitions(client_install_test PRIVATE
    PLS4D_CMAKE_COMMAND="${CMAKE_COMMAND}"
    PLS4D_MAKE_PROGRAM="${CMAKE_MAKE_PROGRAM}"
    PLS4D_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
    PLS4D_C_COMPILER="${CMAKE_C_COMPILER}"
    PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PLS4D_BUILD_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(client_install_test pls4d_client pls4d_listen)
  gtest_discover_tests(client_install_test
    PROPERTIES LABELS integration TIMEOUT 600 ENVIRONMENT "${_client_test_env}"
    DISCOVERY_TIMEOUT 60)

  # pls4d_listen against the project's publisher, pls4d run --publish.
  if(TARGET pls4d AND TARGET pls4d-network)
    add_executable(client_pipeline_test pipeline_test.cpp)
    target_link_libraries(client_pipeline_test PRIVATE pls4d::kitti pls4d::testing GTest::gtest_main pls4d_warnings)
    add_dependencies(client_pipeline_test pls4d pls4d-network pls4d_listen)
    gtest_discover_tests(client_pipeline_test
      PROPERTIES LABELS integration TIMEOUT 120 ENVIRONMENT "${_client_test_env}"
      DISCOVERY_TIMEOUT 60)
  endif()
endif()
