# The DDS message types, generated once into one INTERFACE target (pls4d::idl).
# Only libs/transport links it; everything else uses the C++ types of pls4d::transport.
# libs/transport (configured first) already found Cyclone DDS and made ddsc global.
if(NOT TARGET CycloneDDS::ddsc)
  find_package(CycloneDDS REQUIRED)
endif()
idlc_generate(TARGET pls4d_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/pls4d.idl DEFAULT_EXTENSIBILITY final)
target_link_libraries(pls4d_idl INTERFACE CycloneDDS::ddsc)
add_library(pls4d::idl ALIAS pls4d_idl)
