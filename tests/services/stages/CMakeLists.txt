# The stage services' message mapping and options (unit), the compose file (unit) and the
# sampler's feedback timeout with a real volume_sampler process (integration).
if(TARGET pls4d_stage_messages)
  pls4d_add_test(stage_messages_test LABEL unit
    SOURCES stage_messages_test.cpp stage_service_options_test.cpp compose_test.cpp
    LIBS pls4d::stage_messages)
  target_compile_definitions(stage_messages_test PRIVATE PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(TARGET volume_sampler)
  pls4d_add_test(sampler_feedback_test LABEL integration
    SOURCES sampler_feedback_test.cpp
    LIBS pls4d::stage_messages)
  add_dependencies(sampler_feedback_test volume_sampler)
endif()
