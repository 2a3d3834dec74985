pls4d_add_test(clustering_test LABEL unit
  SOURCES clustering_options_test.cpp membership_test.cpp clusterer_test.cpp clusterer_reference_test.cpp
  LIBS pls4d::clustering)
