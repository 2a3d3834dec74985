# pls4d_listen: an example of the pls4d_client library, buildable on its own:
#   cmake -S . -B build -G Ninja -DCMAKE_PREFIX_PATH=<prefix of pls4d_client> && cmake --build build
# In the pls4d tree it is built against the library target directly.
cmake_minimum_required(VERSION 3.22)
# C too: PCL io brings in VTK, whose CMake config refers to MPI::MPI_C and fails without it.
project(pls4d_listen LANGUAGES C CXX)

if(NOT TARGET pls4d_client::pls4d_client)
  find_package(pls4d_client REQUIRED)
endif()
find_package(PCL 1.13 REQUIRED QUIET COMPONENTS common io)  # io: --pcd-dir

add_executable(pls4d_listen main.cpp)
target_compile_features(pls4d_listen PRIVATE cxx_std_17)
target_link_libraries(pls4d_listen PRIVATE pls4d_client::pls4d_client pcl_io)
if(TARGET pls4d_warnings)  # the pls4d tree's warning flags
  target_link_libraries(pls4d_listen PRIVATE pls4d_warnings)
endif()
