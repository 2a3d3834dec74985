# pls4d_client: the PCL client library for users' own programs, and its example pls4d_listen.
# A user's install holds this library alone, so it links only Cyclone DDS and PCL, none of the
# project's libraries, and compiles idl/labelled_points.idl itself. Installed on its own with
#   cmake --install BUILD --component pls4d_client --prefix PREFIX
# then found with find_package(pls4d_client) (CMAKE_PREFIX_PATH=PREFIX).
if(NOT TARGET CycloneDDS::ddsc)
  find_package(CycloneDDS REQUIRED)
endif()
find_package(PCL 1.13 REQUIRED QUIET COMPONENTS common)  # QUIET: PCL lists every optional part it lacks
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_pls4d_client_idl ${PROJECT_SOURCE_DIR}/idl/labelled_points.idl)
idlc_generate(TARGET pls4d_client_idl FILES ${_pls4d_client_idl} DEFAULT_EXTENSIBILITY final)

# Shared, with hidden symbols but for the API (PLS4D_CLIENT_API): the generated type support
# and the DDS calls stay inside it.
add_library(pls4d_client SHARED src/listener.cpp)
add_library(pls4d_client::pls4d_client ALIAS pls4d_client)
set_target_properties(pls4d_client PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_compile_features(pls4d_client PUBLIC cxx_std_17)
target_include_directories(pls4d_client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pls4d_client
  PUBLIC pcl_common
  PRIVATE CycloneDDS::ddsc $<BUILD_INTERFACE:pls4d_client_idl> $<BUILD_INTERFACE:pls4d_warnings>)

# The example, built in the tree too (its CMakeLists.txt also works on its own).
add_subdirectory(examples/pls4d_listen)

# Installed by the component only: the library, its header, the IDL (for other languages),
# the example's sources and the CMake package (config, version, targets).
set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/pls4d_client)
install(TARGETS pls4d_client EXPORT pls4d_clientTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT pls4d_client
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT pls4d_client
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT pls4d_client)
install(DIRECTORY include/pls4d_client DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT pls4d_client)
install(FILES ${_pls4d_client_idl} DESTINATION ${CMAKE_INSTALL_DATADIR}/pls4d_client COMPONENT pls4d_client)
install(FILES examples/pls4d_listen/CMakeLists.txt examples/pls4d_listen/main.cpp
  DESTINATION ${CMAKE_INSTALL_DATADIR}/pls4d_client/examples/pls4d_listen COMPONENT pls4d_client)
install(EXPORT pls4d_clientTargets NAMESPACE pls4d_client:: DESTINATION ${_cmake_dir} COMPONENT pls4d_client)
set(PLS4D_CLIENT_IDL_DIR ${CMAKE_INSTALL_DATADIR}/pls4d_client)
configure_package_config_file(cmake/pls4d_clientConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/pls4d_clientConfig.cmake
  INSTALL_DESTINATION ${_cmake_dir}
  PATH_VARS PLS4D_CLIENT_IDL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pls4d_clientConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pls4d_clientConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/pls4d_clientConfigVersion.cmake
  DESTINATION ${_cmake_dir} COMPONENT pls4d_client)
