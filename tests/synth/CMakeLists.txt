pls4d_add_test(synth_test LABEL unit
  SOURCES synth_options_test.cpp primitive_test.cpp generator_test.cpp
  LIBS pls4d::synth pls4d::kitti)
pls4d_add_test(synth_roundtrip_test LABEL integration
  SOURCES roundtrip_test.cpp
  LIBS pls4d::synth pls4d::kitti)
pls4d_add_test(synth_realdata_test LABEL realdata
  SOURCES realdata_test.cpp
  LIBS pls4d::synth pls4d::kitti)
