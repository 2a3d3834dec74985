# Tests of the services, one folder each (common = services/common); folders not there yet are skipped.
# The process-level tests (launch, chain, multihost, security, docker) need pls4d and all seven
# services: scripts/launch refuses to start without any of them.
set(PLS4D_ALL_SERVICES_BUILT TRUE)
foreach(_target pls4d scan_ingest ego_align volume_sampler inference tracker metrics_sink public_output)
  if(NOT TARGET ${_target})
    set(PLS4D_ALL_SERVICES_BUILT FALSE)
  endif()
endforeach()
file(GLOB _service_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${_service_test_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
