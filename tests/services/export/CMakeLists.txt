# pls4d export as a process (pls4d -> pls4d-pcl): files read back through PCL's readers, bad input.
if(TARGET pls4d AND TARGET pls4d-pcl)
  find_package(PCL 1.13 REQUIRED QUIET COMPONENTS common io)
  pls4d_add_test(export_test LABEL integration
    SOURCES export_test.cpp
    LIBS pls4d::kitti pls4d::interop pcl_common pcl_io)
  add_dependencies(export_test pls4d pls4d-pcl)
endif()
