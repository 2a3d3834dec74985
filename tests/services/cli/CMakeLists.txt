# Bad input to the command-line tools and services as processes (no DDS traffic).
if(TARGET pls4d AND TARGET pls4d-network AND TARGET ego_align)
  pls4d_add_test(bad_input_cli_test LABEL integration
    SOURCES bad_input_cli_test.cpp
    LIBS pls4d::core)
  add_dependencies(bad_input_cli_test pls4d pls4d-network ego_align)
endif()
