# pls4d::stage_messages: library types <-> DDS messages and the stage services' options, shared
# by volume_sampler, inference, tracker and metrics_sink (services only; libraries know no DDS).
# Its own include root, so that services linking only pls4d::service_common (scan_ingest,
# ego_align) do not see headers that need pls4d::pipeline.
add_library(pls4d_stage_messages STATIC src/stage_messages.cpp src/stage_service_options.cpp)
add_library(pls4d::stage_messages ALIAS pls4d_stage_messages)
target_include_directories(pls4d_stage_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pls4d_stage_messages PUBLIC pls4d::transport pls4d::pipeline pls4d::metrics PRIVATE yaml-cpp pls4d_warnings)
