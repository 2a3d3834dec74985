# docker/runtime-packages.txt against the built binaries (ldd + dpkg + apt-get -s; no Docker engine).
if(PLS4D_ALL_SERVICES_BUILT)
  pls4d_add_test(docker_runtime_test LABEL integration
    SOURCES docker_runtime_test.cpp
    LIBS pls4d::core)
  target_compile_definitions(docker_runtime_test PRIVATE PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(docker_runtime_test pls4d volume_sampler inference tracker metrics_sink scan_ingest ego_align
    public_output)
endif()
