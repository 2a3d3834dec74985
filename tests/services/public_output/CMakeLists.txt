# public_output: the public topics end to end (processes, DDS domains 72-76): recordings decoded
# by tests/node, a live ROS-shaped subscriber, a stuck subscriber. (Its frame join is tested in
# tests/services/common.)
if(TARGET pls4d AND TARGET pls4d-network AND TARGET public_output AND TARGET scan_ingest AND TARGET ego_align
   AND TARGET volume_sampler AND TARGET inference AND TARGET tracker AND TARGET metrics_sink)
  pls4d_add_test(public_output_chain_test LABEL integration TIMEOUT 600
    SOURCES public_output_chain_test.cpp
    LIBS pls4d::transport pls4d::interop nlohmann_json::nlohmann_json)
  target_compile_definitions(public_output_chain_test PRIVATE PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(public_output_chain_test pls4d pls4d-network public_output scan_ingest ego_align volume_sampler
    inference tracker metrics_sink)
endif()
