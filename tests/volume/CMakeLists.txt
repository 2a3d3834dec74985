pls4d_add_test(volume_test LABEL unit
  SOURCES
    grid_subsample_test.cpp
    weighted_sampling_test.cpp
    label_transfer_test.cpp
    fallback_predictions_test.cpp
    objectness_target_test.cpp
    volume_options_test.cpp
    volume_builder_test.cpp
    sensor_height_test.cpp
  LIBS pls4d::volume pls4d::alignment pls4d::core)

# Real frames need the kitti readers; skipped from the build until they exist.
if(TARGET pls4d_kitti)
  pls4d_add_test(volume_realdata_test LABEL realdata
    SOURCES volume_realdata_test.cpp
    LIBS pls4d::volume pls4d::alignment pls4d::kitti pls4d::core)
endif()
