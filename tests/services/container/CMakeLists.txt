# The image built and run with podman (scripts/container): the containerised chain gives the
# one-process predictions. It builds an image (a full build inside it), so it is not part of the
# default run: scripts/test --container runs it (label container).
if(PLS4D_ALL_SERVICES_BUILT)
  add_test(NAME ContainerTest.ServicesInContainersGiveTheOneProcessPredictions
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/container_matches_run.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
            ${CMAKE_BINARY_DIR}/test-out/container)
  set_tests_properties(ContainerTest.ServicesInContainersGiveTheOneProcessPredictions PROPERTIES
    LABELS "slow;container" TIMEOUT 5400 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# Bad arguments are refused (exit 2, named) before anything is installed or started: default run.
add_test(NAME ContainerBadInputTest.BadArgumentsAreNamedBeforeAnythingStarts
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/container_bad_input.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/test-out/container_bad_input)
set_tests_properties(ContainerBadInputTest.BadArgumentsAreNamedBeforeAnythingStarts PROPERTIES LABELS integration TIMEOUT 60)
