pls4d_add_test(tracking_test LABEL unit
  SOURCES hungarian_test.cpp tracking_options_test.cpp association_tracker_test.cpp kalman_tracker_test.cpp
          tracker_state_test.cpp
  LIBS pls4d::tracking pls4d::clustering)
