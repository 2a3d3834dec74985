# pls4d::render: pictures (PNG) of labelled scans and of per-class scores. No DDS, no torch.
find_package(PNG REQUIRED)
pls4d_add_library(render
  SOURCES
    src/image.cpp
    src/png.cpp
    src/font.cpp
    src/bev.cpp
    src/frame_picture.cpp
    src/chart_frame.cpp
    src/bar_chart.cpp
    src/line_chart.cpp
  DEPS pls4d::core
  PRIVATE_DEPS pls4d::interop PNG::PNG)
