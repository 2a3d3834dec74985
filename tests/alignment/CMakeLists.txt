pls4d_add_test(alignment_test LABEL unit
  SOURCES aligner_test.cpp pose_check_test.cpp
  LIBS pls4d::alignment)

# Real frames need the kitti readers; skipped from the build until they exist.
if(TARGET pls4d_kitti)
  pls4d_add_test(alignment_realdata_test LABEL realdata
    SOURCES alignment_realdata_test.cpp
    LIBS pls4d::alignment pls4d::kitti pls4d::core nanoflann::nanoflann)
endif()
