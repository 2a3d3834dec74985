# Which binaries load LibTorch, and the --help footprint of those that must not (processes).
if(TARGET pls4d AND TARGET pls4d-network AND TARGET inference AND TARGET volume_sampler AND TARGET tracker
   AND TARGET metrics_sink AND TARGET scan_ingest AND TARGET ego_align)
  pls4d_add_test(footprint_test LABEL integration
    SOURCES footprint_test.cpp
    LIBS pls4d::core)
  add_dependencies(footprint_test pls4d pls4d-network volume_sampler inference tracker metrics_sink scan_ingest ego_align
    public_output)
endif()
