# The DDS message types, generated into INTERFACE targets: pls4d::idl (the pipeline's own
# messages) and pls4d::labelled_points_idl (the public, ROS 2-shaped outputs).
# Only libs/transport links them; everything else uses the C++ types of pls4d::transport.
# libs/transport (configured first) already found Cyclone DDS and made ddsc global.
if(NOT TARGET CycloneDDS::ddsc)
  find_package(CycloneDDS REQUIRED)
endif()
idlc_generate(TARGET pls4d_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/pls4d.idl DEFAULT_EXTENSIBILITY final)
target_link_libraries(pls4d_idl INTERFACE CycloneDDS::ddsc)
add_library(pls4d::idl ALIAS pls4d_idl)
idlc_generate(TARGET pls4d_labelled_points_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/labelled_points.idl
  DEFAULT_EXTENSIBILITY final)
target_link_libraries(pls4d_labelled_points_idl INTERFACE CycloneDDS::ddsc)
add_library(pls4d::labelled_points_idl ALIAS pls4d_labelled_points_idl)
