# The six services over three network namespaces (scripts/multihost): the same predictions as
# one process. Needs root for the namespaces; skipped (77) without it.
if(PLS4D_ALL_SERVICES_BUILT)
  add_test(NAME MultiHostTest.ChainOverThreeNetworkNamespacesGivesTheOneProcessPredictions
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/multihost --build ${CMAKE_BINARY_DIR}
            --out ${CMAKE_BINARY_DIR}/test-out/multihost)
  set_tests_properties(MultiHostTest.ChainOverThreeNetworkNamespacesGivesTheOneProcessPredictions PROPERTIES
    LABELS integration TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
