find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers: where ../shared/data is, temporary folders.
add_library(pls4d_testing STATIC testing/test_paths.cpp testing/process.cpp testing/node_tools.cpp)
add_library(pls4d::testing ALIAS pls4d_testing)
target_include_directories(pls4d_testing PUBLIC testing/include)
target_link_libraries(pls4d_testing PUBLIC pls4d::core GTest::gtest PRIVATE pls4d_warnings)
target_compile_definitions(pls4d_testing PRIVATE
  PLS4D_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  PLS4D_BINARY_DIR="${PROJECT_BINARY_DIR}"
  PLS4D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# pls4d_add_test(<name> LABEL <unit|integration|realdata> SOURCES ... LIBS ...)
# One gtest executable; every TEST inside it becomes a ctest test with that label.
function(pls4d_add_test name)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} pls4d::testing GTest::gtest_main pls4d_warnings)
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

pls4d_add_test(testing_test LABEL unit SOURCES testing/test_paths_test.cpp)

# Each library's tests live in tests/<lib>/; folders not there yet are skipped.
set(PLS4D_TEST_DIRS core kitti synth metrics alignment volume clustering tracking model interop render transport pipeline services client
    CACHE STRING "Test folders to build (all by default; a subset speeds up work on one library)")
foreach(dir ${PLS4D_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(fuzz)  # fuzz targets; smoke-run as ctests (labels unit, fuzz-smoke)
