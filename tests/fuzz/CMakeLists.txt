# Fuzz targets: one per kind of input pls4d reads from outside (SemanticKITTI files, YAML
# options, DDS samples, checkpoints). Each .cpp defines LLVMFuzzerTestOneInput; README.md lists
# them. With PLS4D_FUZZ (clang, scripts/fuzz) they link libFuzzer. In every other build they
# link standalone_driver.cpp instead: libFuzzer needs clang, which the product build, CI and a
# fresh machine do not have (g++ only), and this driver of our own lets each of those builds
# link every target and smoke-run it as a ctest (labels unit and fuzz-smoke): its seeds, then a
# fixed number of deterministic mutations of them.
set(PLS4D_FUZZ_SMOKE_MUTATIONS 2000 CACHE STRING "Mutations each fuzz-smoke ctest runs through its target")

if(NOT PLS4D_FUZZ)
  add_library(pls4d_fuzz_driver STATIC standalone_driver.cpp)
  target_link_libraries(pls4d_fuzz_driver PRIVATE pls4d_warnings)
endif()
# Every target, so that scripts/fuzz builds these and nothing else.
add_custom_target(fuzz_targets)

# pls4d_add_fuzz_target(<name> LIBS ... [SOURCES ...] [SEEDS <files>] [MUTATIONS n])
# fuzz_<name> from <name>.cpp. Its seed corpus, seeds/<name>/ in the build folder, holds the
# committed files of seeds/<name>/ and the SEEDS files (e.g. shipped config/*.yaml).
function(pls4d_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "MUTATIONS" "SOURCES;LIBS;SEEDS" ${ARGN})
  if(NOT ARG_MUTATIONS)
    set(ARG_MUTATIONS ${PLS4D_FUZZ_SMOKE_MUTATIONS})
  endif()
  set(target fuzz_${name})
  add_executable(${target} ${name}.cpp ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} spdlog::spdlog pls4d_warnings)
  add_dependencies(fuzz_targets ${target})

  set(seed_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
  file(MAKE_DIRECTORY ${seed_dir})
  file(GLOB committed CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name}/*)
  foreach(seed ${committed} ${ARG_SEEDS})
    get_filename_component(base ${seed} NAME)
    configure_file(${seed} ${seed_dir}/${base} COPYONLY)
  endforeach()

  if(PLS4D_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(${target} PRIVATE pls4d_fuzz_driver)
    add_test(NAME fuzz_smoke.${name} COMMAND ${target} --mutations ${ARG_MUTATIONS} ${seed_dir}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(fuzz_smoke.${name} PROPERTIES LABELS "unit;fuzz-smoke" TIMEOUT 120)
  endif()
endfunction()

set(_config ${PROJECT_SOURCE_DIR}/config)

# SemanticKITTI readers (libs/kitti).
foreach(reader scan labels poses calib times sequence)
  pls4d_add_fuzz_target(kitti_${reader} LIBS pls4d::kitti)
endforeach()

# YAML option loaders, seeded with the shipped configuration.
pls4d_add_fuzz_target(yaml_public_output LIBS pls4d::interop SEEDS ${_config}/public_output.yaml)
pls4d_add_fuzz_target(yaml_alignment LIBS pls4d::alignment SEEDS ${_config}/volume.yaml)
pls4d_add_fuzz_target(yaml_metrics LIBS pls4d::metrics SEEDS ${_config}/metrics.yaml)
pls4d_add_fuzz_target(yaml_clustering LIBS pls4d::clustering SEEDS ${_config}/clustering.yaml)
pls4d_add_fuzz_target(yaml_pipeline LIBS pls4d::pipeline SEEDS ${_config}/pipeline.yaml)
target_compile_definitions(fuzz_yaml_pipeline PRIVATE PLS4D_FUZZ_CONFIG_DIR="${_config}")
pls4d_add_fuzz_target(yaml_tracker LIBS pls4d::tracking SEEDS ${_config}/tracking.yaml)
pls4d_add_fuzz_target(yaml_transport LIBS pls4d::transport SEEDS ${_config}/qos.yaml)
pls4d_add_fuzz_target(yaml_volume LIBS pls4d::volume SEEDS ${_config}/volume.yaml)
pls4d_add_fuzz_target(yaml_synth LIBS pls4d::synth SEEDS ${_config}/synth.yaml)
# scan_ingest's options are compiled into its executable, not a library.
pls4d_add_fuzz_target(yaml_ingest LIBS pls4d::core yaml-cpp SEEDS ${_config}/scan_ingest.yaml
  SOURCES ${PROJECT_SOURCE_DIR}/services/scan_ingest/ingest_options.cpp)
target_include_directories(fuzz_yaml_ingest PRIVATE ${PROJECT_SOURCE_DIR}/services/scan_ingest)
pls4d_add_fuzz_target(yaml_stage_services LIBS pls4d::stage_messages SEEDS ${_config}/stage_services.yaml)
pls4d_add_fuzz_target(yaml_common LIBS pls4d::service_common SEEDS ${_config}/services.yaml)
pls4d_add_fuzz_target(yaml_label_config LIBS pls4d::core SEEDS ${_config}/semantic-kitti.yaml)
pls4d_add_fuzz_target(yaml_architecture LIBS pls4d::model_config
  SEEDS ${_config}/model/cpu_small.yaml ${_config}/model/paper.yaml ${_config}/model/tiny_test.yaml)
pls4d_add_fuzz_target(yaml_train_config LIBS pls4d::model_config SEEDS ${_config}/train.yaml)

# DDS samples -> pls4d types: libs/transport's fromIdl (its src/convert.hpp), then the stage
# services' conversions (pls4d::stage_messages). No DDS participant.
set(_idl_libs pls4d::transport pls4d::idl pls4d::labelled_points_idl)
foreach(msg raw_scan ground_truth metrics_report stage_timing service_status instance_array)
  pls4d_add_fuzz_target(msg_${msg} LIBS ${_idl_libs})
endforeach()
pls4d_add_fuzz_target(msg_point_cloud2 LIBS ${_idl_libs} pls4d::interop)
foreach(msg scan_pose volume network_output labelled_scan feedback)
  pls4d_add_fuzz_target(msg_${msg} LIBS ${_idl_libs} pls4d::stage_messages)
endforeach()
foreach(msg raw_scan ground_truth metrics_report stage_timing service_status instance_array point_cloud2 scan_pose volume
    network_output labelled_scan feedback)
  target_include_directories(fuzz_msg_${msg} PRIVATE ${PROJECT_SOURCE_DIR}/libs/transport/src)
endforeach()

# Checkpoints (LibTorch). Each input builds a network, so fewer smoke mutations; the seed is a
# checkpoint of a tiny network that the target itself writes after linking.
pls4d_add_fuzz_target(checkpoint LIBS pls4d::model MUTATIONS 300)
pls4d_torch_target(fuzz_checkpoint)
add_custom_command(TARGET fuzz_checkpoint POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E env PLS4D_FUZZ_WRITE_SEED=${CMAKE_CURRENT_BINARY_DIR}/seeds/checkpoint/tiny.pt
          $<TARGET_FILE:fuzz_checkpoint>
  COMMENT "Writing the checkpoint fuzz seed")

# What the targets found, as unit tests (one per fixed bug).
pls4d_add_test(fuzz_regression_test LABEL unit SOURCES regression_test.cpp LIBS pls4d::stage_messages pls4d::idl)
target_include_directories(fuzz_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/libs/transport/src)  # convert.hpp
pls4d_add_test(fuzz_checkpoint_regression_test LABEL unit SOURCES checkpoint_regression_test.cpp LIBS pls4d::model)
pls4d_torch_target(fuzz_checkpoint_regression_test)
target_compile_definitions(fuzz_checkpoint_regression_test PRIVATE PLS4D_FUZZ_SEED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/seeds")
target_include_directories(fuzz_checkpoint_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/libs/model/src)  # child_process_read.hpp
# A test of libs/model that loads LibTorch: it sits with the network's own tests, the only test
# executables FootprintTest lets load it.
set_target_properties(fuzz_checkpoint_regression_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/model)
