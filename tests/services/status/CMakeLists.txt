# `pls4d status` against real service processes (DDS only on loopback, domain 75).
if(TARGET pls4d AND TARGET tracker AND TARGET volume_sampler)
  pls4d_add_test(status_cli_test LABEL integration
    SOURCES status_cli_test.cpp
    LIBS pls4d::core nlohmann_json::nlohmann_json)
  add_dependencies(status_cli_test pls4d tracker volume_sampler)
endif()
