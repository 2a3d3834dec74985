# CDR, ros2msg schemas and MCAP recordings; the recordings are also read back with Foxglove's and
# @mcap/core's JavaScript readers (tests/node, installed by scripts/setup).
pls4d_add_test(interop_recording_test LABEL unit
  SOURCES ros_cdr_test.cpp ros_schemas_test.cpp mcap_writer_test.cpp recording_node_test.cpp
  LIBS pls4d::interop nlohmann_json::nlohmann_json)
target_compile_definitions(interop_recording_test PRIVATE PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The public output itself: point layout, colours, instances, velocities, options (+ real data).
pls4d_add_test(interop_public_output_test LABEL unit
  SOURCES public_output_test.cpp
  LIBS pls4d::interop pls4d::kitti pls4d::alignment)
