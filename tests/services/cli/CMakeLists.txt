# Bad input to the command-line tools and services as processes (DDS only on loopback, domain 71).
if(TARGET pls4d AND TARGET pls4d-network AND TARGET ego_align AND TARGET scan_ingest)
  pls4d_add_test(bad_input_cli_test LABEL integration
    SOURCES bad_input_cli_test.cpp
    LIBS pls4d::core nlohmann_json::nlohmann_json)
  add_dependencies(bad_input_cli_test pls4d pls4d-network ego_align scan_ingest)
endif()
# scripts/crossval end to end on small synthetic data (tiny model): about a minute.
if(TARGET pls4d AND TARGET pls4d-network)
  pls4d_add_test(crossval_script_test LABEL integration
    SOURCES crossval_script_test.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(crossval_script_test PRIVATE PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(crossval_script_test pls4d pls4d-network)
endif()
