# DDS Security (scripts/bench_security, oracle, 12 synthetic frames): (a) the secured chain gives
# the open chain's predictions; (b) participants without a certificate or with another CA's get
# nothing and inject nothing; (c) a tampered permissions or governance document stops a service
# at start; (d) the public output is open or secured by the governance. About 2 min.
if(PLS4D_ALL_SERVICES_BUILT AND TARGET pls4d_listen)
  add_test(NAME SecurityTest.SecuredChainMatchesTheOpenOneAndKeepsStrangersOut
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/bench_security --backend oracle --build ${CMAKE_BINARY_DIR}
            --out ${CMAKE_BINARY_DIR}/test-out/bench_security)
  set_tests_properties(SecurityTest.SecuredChainMatchesTheOpenOneAndKeepsStrangersOut PROPERTIES
    LABELS "integration;slow" TIMEOUT 900)
endif()
# scripts/security on bad input (no DDS): refusals exit 2 naming the problem, check names the file.
add_test(NAME SecurityInitTest.BadArgumentsAndTamperedFilesAreRefusedByName
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/init_bad_input.sh)
set_tests_properties(SecurityInitTest.BadArgumentsAndTamperedFilesAreRefusedByName PROPERTIES LABELS unit TIMEOUT 120)
