pls4d_add_test(kitti_files_test LABEL unit
  SOURCES scan_file_test.cpp label_file_test.cpp poses_file_test.cpp calib_file_test.cpp times_file_test.cpp
          prediction_test.cpp
  LIBS pls4d::kitti)
pls4d_add_test(kitti_sequence_test LABEL unit
  SOURCES sequence_test.cpp dataset_test.cpp synthetic_sequence.cpp
  LIBS pls4d::kitti)
pls4d_add_test(kitti_realdata_test LABEL realdata
  SOURCES realdata_test.cpp
  LIBS pls4d::kitti)
