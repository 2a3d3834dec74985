pls4d_add_test(core_test LABEL unit
  SOURCES error_test.cpp point_cloud_test.cpp label_config_test.cpp yaml_section_test.cpp atomic_file_test.cpp
          parallel_ranges_test.cpp
  LIBS pls4d::core)
