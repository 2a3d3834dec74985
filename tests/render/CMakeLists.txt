pls4d_add_test(render_test LABEL unit
  SOURCES image_test.cpp font_test.cpp bev_test.cpp frame_picture_test.cpp bar_chart_test.cpp line_chart_test.cpp
  LIBS pls4d::render pls4d::interop)

# PNGs decoded by pngjs (tests/node, installed by scripts/setup with npm ci), not by libpng.
find_program(PLS4D_NODE node)
add_library(pls4d_png_check STATIC png_check.cpp)
target_include_directories(pls4d_png_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pls4d_png_check PUBLIC pls4d::render GTest::gtest nlohmann_json::nlohmann_json
  PRIVATE pls4d_warnings)
target_compile_definitions(pls4d_png_check PRIVATE
  PLS4D_NODE_PATH="${PLS4D_NODE}"
  PLS4D_CHECK_PNG_SCRIPT="${PROJECT_SOURCE_DIR}/tests/node/check_png.js")

pls4d_add_test(render_png_test LABEL unit
  SOURCES png_test.cpp
  LIBS pls4d_png_check pls4d::render pls4d::interop)

# Runs the built CLI (render, eval --plot, plot-training); the binary's path comes from CMake.
pls4d_add_test(render_cli_test LABEL integration
  SOURCES render_cli_test.cpp
  LIBS pls4d_png_check pls4d::render pls4d::kitti)
target_compile_definitions(render_cli_test PRIVATE PLS4D_CLI_PATH="$<TARGET_FILE:pls4d>")
add_dependencies(render_cli_test pls4d)

pls4d_add_test(render_realdata_test LABEL realdata
  SOURCES render_realdata_test.cpp
  LIBS pls4d_png_check pls4d::render pls4d::kitti)
target_compile_definitions(render_realdata_test PRIVATE PLS4D_CLI_PATH="$<TARGET_FILE:pls4d>")
add_dependencies(render_realdata_test pls4d)
