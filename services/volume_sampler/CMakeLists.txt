# volume_sampler: pls4d/raw_scan + pls4d/scan_pose + feedback (pls4d/feedback) -> pls4d/volume.
add_executable(volume_sampler main.cpp)
target_link_libraries(volume_sampler PRIVATE pls4d::stage_messages pls4d::service_common pls4d_warnings)
