pls4d_add_test(metrics_test LABEL unit
  SOURCES lstq_test.cpp panoptic_mots_test.cpp evaluator_test.cpp
  LIBS pls4d::metrics)

pls4d_add_test(metrics_realdata_test LABEL realdata
  SOURCES realdata_test.cpp
  LIBS pls4d::metrics pls4d::kitti)
