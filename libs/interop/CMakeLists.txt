# pls4d::interop: the public outputs as other software reads them (ROS 2 PointCloud2 and the
# instance list as plain values, their colours, CDR encoding and MCAP recording). No DDS, no torch.
pls4d_add_library(interop
  SOURCES
    src/crc32.cpp
    src/label_colors.cpp
    src/labelled_points.cpp
    src/labelled_points_recorder.cpp
    src/mcap_writer.cpp
    src/ros_cdr.cpp
    src/ros_schemas.cpp
    src/instance_summary.cpp
    src/public_output.cpp
    src/public_output_options.cpp
  DEPS pls4d::core
  PRIVATE_DEPS yaml-cpp)
