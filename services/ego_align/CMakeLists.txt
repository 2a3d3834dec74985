# ego_align: pls4d/raw_scan -> pls4d/scan_pose through pls4d::alignment.
add_executable(ego_align main.cpp)
target_link_libraries(ego_align PRIVATE pls4d::service_common pls4d::alignment pls4d::kitti pls4d::interop pls4d_warnings)
