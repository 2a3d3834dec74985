cmake_minimum_required(VERSION 3.22)
# C is enabled because Cyclone DDS's idlc emits C.
project(pls4d VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PLS4D_WERROR "Treat warnings as errors (on in CI)" OFF)
option(PLS4D_BUILD_TESTS "Build the tests" ON)
option(PLS4D_BUILD_BENCHMARKS "Build the benchmarks" ON)

# Sanitizers and fuzzing, each in a build folder of its own. PLS4D_SANITIZE (scripts/test
# --sanitize, build-sanitize): everything with AddressSanitizer and UndefinedBehaviorSanitizer.
# PLS4D_FUZZ (scripts/fuzz, build-fuzz, clang only): the same plus libFuzzer's coverage
# instrumentation; the targets in tests/fuzz then link libFuzzer's main instead of our driver.
# Third-party libraries (LibTorch, OpenBLAS, Cyclone DDS) are not instrumented.
option(PLS4D_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(PLS4D_FUZZ "Build tests/fuzz as libFuzzer targets, everything instrumented (clang)" OFF)
if(PLS4D_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PLS4D_FUZZ needs clang's libFuzzer: configure with CC=clang CXX=clang++ (scripts/fuzz)")
endif()
# PLS4D_FUZZ_ASAN=OFF (scripts/fuzz --no-asan, build-fuzz-ubsan) keeps only UBSan: for targets whose
# time is all in uninstrumented LibTorch (the checkpoint loader), ASan there checks little and
# costs most of the speed.
option(PLS4D_FUZZ_ASAN "With PLS4D_FUZZ: AddressSanitizer too (else UBSan only)" ON)
if(PLS4D_SANITIZE OR (PLS4D_FUZZ AND PLS4D_FUZZ_ASAN))
  # -g1: line tables only, so reports name file:line without full debug info in the torch units.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
  # GCC's -Wmaybe-uninitialized gives false positives under -fsanitize=address (GCC documents
  # that sanitizers change its flow analysis): LibTorch's c10::optional inlined into our code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
elseif(PLS4D_FUZZ)
  add_compile_options(-fsanitize=undefined -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=undefined)
endif()
if(PLS4D_FUZZ)
  # A UB report must stop the run, so libFuzzer records it as a crash with its input.
  add_compile_options(-fsanitize=fuzzer-no-link -fno-sanitize-recover=undefined)
endif()

# Warnings for our own targets only (third-party headers are included as SYSTEM).
add_library(pls4d_warnings INTERFACE)
target_compile_options(pls4d_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${PLS4D_WERROR}>:-Werror>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

# A translation unit that includes <torch/torch.h> takes about 1 GB to compile; the torch_units
# job pool (Ninja) keeps that many of them from running at once on a small machine. Default: one
# per 1.5 GB of physical memory, at least 1.
cmake_host_system_information(RESULT _pls4d_mem_mb QUERY TOTAL_PHYSICAL_MEMORY)
math(EXPR _pls4d_torch_jobs "${_pls4d_mem_mb} / 1536")
if(_pls4d_torch_jobs LESS 1)
  set(_pls4d_torch_jobs 1)
endif()
set(PLS4D_TORCH_COMPILE_JOBS ${_pls4d_torch_jobs} CACHE STRING "LibTorch sources compiled at once (job pool torch_units)")
set_property(GLOBAL APPEND PROPERTY JOB_POOLS torch_units=${PLS4D_TORCH_COMPILE_JOBS})
# pls4d_torch_target(<target>...): compile these targets' sources in the torch_units pool.
function(pls4d_torch_target)
  foreach(t ${ARGN})
    set_property(TARGET ${t} PROPERTY JOB_POOL_COMPILE torch_units)
  endforeach()
endfunction()

# Where the binaries find config/ when no --config is given (overridable with PLS4D_CONFIG_DIR).
set(PLS4D_CONFIG_DIR "${PROJECT_SOURCE_DIR}/config")

# pls4d_add_library(<name> SOURCES ... DEPS ...): a static library pls4d::<name> in libs/<name>.
function(pls4d_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(pls4d_${name} STATIC ${ARG_SOURCES})
  add_library(pls4d::${name} ALIAS pls4d_${name})
  target_include_directories(pls4d_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(pls4d_${name} PUBLIC ${ARG_DEPS} PRIVATE pls4d_warnings ${ARG_PRIVATE_DEPS})
endfunction()

# Libraries in dependency order; a library whose folder is not there yet is skipped.
set(PLS4D_LIBS core kitti synth metrics alignment volume clustering tracking model interop render transport pipeline client)
foreach(lib ${PLS4D_LIBS})
  if(EXISTS ${PROJECT_SOURCE_DIR}/libs/${lib}/CMakeLists.txt)
    add_subdirectory(libs/${lib})
  endif()
endforeach()

if(EXISTS ${PROJECT_SOURCE_DIR}/idl/CMakeLists.txt)
  add_subdirectory(idl)
endif()
add_subdirectory(services)

if(PLS4D_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
