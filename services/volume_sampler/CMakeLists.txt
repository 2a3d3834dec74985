# pls4d::stage_messages: library types <-> DDS messages and the stage services' options, shared
# by volume_sampler, inference, tracker and metrics_sink (services only; libraries know no DDS).
add_library(pls4d_stage_messages STATIC src/stage_messages.cpp src/stage_service_options.cpp)
add_library(pls4d::stage_messages ALIAS pls4d_stage_messages)
target_include_directories(pls4d_stage_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pls4d_stage_messages PUBLIC pls4d::transport pls4d::pipeline PRIVATE yaml-cpp pls4d_warnings)

# volume_sampler: pls4d/aligned_scan + feedback (pls4d/labelled_scan) -> pls4d/volume.
add_executable(volume_sampler main.cpp)
target_link_libraries(volume_sampler PRIVATE pls4d::stage_messages pls4d::service_common pls4d_warnings)
