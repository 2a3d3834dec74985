# `pls4d run` vs the six services (scripts/launch) as separate processes on small synthetic
# sequences: bit-identical predictions (oracle, Kalman swap, two sensors, network).
if(PLS4D_ALL_SERVICES_BUILT)
  pls4d_add_test(chain_test LABEL integration TIMEOUT 600
    SOURCES chain_test.cpp
    LIBS pls4d::core)
  target_compile_definitions(chain_test PRIVATE PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(chain_test pls4d volume_sampler inference tracker metrics_sink scan_ingest ego_align public_output)
endif()
# Every service answers --help and exits with 0 on SIGTERM (processes, own DDS domain 65).
if(PLS4D_ALL_SERVICES_BUILT)
  pls4d_add_test(service_lifecycle_test LABEL integration
    SOURCES service_lifecycle_test.cpp
    LIBS pls4d::core)
  add_dependencies(service_lifecycle_test pls4d volume_sampler inference tracker metrics_sink scan_ingest ego_align
    public_output)
endif()
# kill -9 of each of the six services mid-sequence (scripts/bench_recovery, oracle, 30 frames at
# 10 Hz): launch restarts it, nothing is lost and LSTQ stays within 0.01 of an undisturbed run.
# Alone (RUN_SERIAL): a restart must come back within the 8 samples a writer keeps for a late
# reader, and beside SecurityTest's chain on 2 cores the sampler's once took 5 frames too long.
if(PLS4D_ALL_SERVICES_BUILT)
  add_test(NAME RecoveryTest.EachServiceKilledMidSequenceRecoversWithNothingLost
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/bench_recovery --build ${CMAKE_BINARY_DIR}
            --out ${CMAKE_BINARY_DIR}/test-out/bench_recovery)
  set_tests_properties(RecoveryTest.EachServiceKilledMidSequenceRecoversWithNothingLost PROPERTIES
    LABELS "integration;slow" TIMEOUT 900 RUN_SERIAL TRUE)
endif()
# volume_sampler.max_backlog 1 with a 25 Hz replay the closed loop cannot keep up with: scans are
# skipped, and each reaches the sink marked (report, label-0 prediction file); nothing is lost
# (domain 49). The same at pipeline pace (--rate 0, domain 59): paced by scan_ingest's replay
# window, the closed loop neither stands still nor loses a frame.
if(PLS4D_ALL_SERVICES_BUILT)
  add_test(NAME SkipWhenBehindTest.SkippedScansReachTheSinkMarkedAndNothingIsLost
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/skip_when_behind.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
            ${CMAKE_BINARY_DIR}/test-out/skip_when_behind)
  set_tests_properties(SkipWhenBehindTest.SkippedScansReachTheSinkMarkedAndNothingIsLost PROPERTIES
    LABELS integration TIMEOUT 300)
  add_test(NAME SkipWhenBehindTest.AReplayAtPipelinePaceNeitherStandsStillNorLosesFrames
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/skip_when_behind.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
            ${CMAKE_BINARY_DIR}/test-out/skip_when_behind_flood 0)
  set_tests_properties(SkipWhenBehindTest.AReplayAtPipelinePaceNeitherStandsStillNorLosesFrames PROPERTIES
    LABELS integration TIMEOUT 300)
endif()
# scripts/launch refuses a sequence listed twice or without scans before it starts a service.
add_test(NAME LaunchBadInputTest.ASequenceListedTwiceOrMissingIsRefusedBeforeAnythingStarts
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/launch_bad_input.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/test-out/launch_bad_input)
set_tests_properties(LaunchBadInputTest.ASequenceListedTwiceOrMissingIsRefusedBeforeAnythingStarts PROPERTIES
  LABELS unit TIMEOUT 60)
