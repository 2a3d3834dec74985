# tracker: pls4d/network_output -> pls4d/labelled_scan and the sampler's pls4d/feedback.
add_executable(tracker main.cpp)
target_link_libraries(tracker PRIVATE pls4d::stage_messages pls4d::service_common pls4d::interop pls4d_warnings)
