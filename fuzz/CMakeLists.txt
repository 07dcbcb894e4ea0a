# libFuzzer targets (COGREC_FUZZ, in a tree built with COGREC_SANITIZE and clang; issue 15): the
# world, scenario and study loaders, the PCD and frame-directory readers of `cogrec recognize` and
# the recognizer on arbitrary depth images. Each is also a CTest test (labels `fuzz` and
# `sanitize`) that fuzzes for COGREC_FUZZ_SECONDS from its seed corpus; what it finds is written
# to build-sanitize/fuzz/findings/. docs/hardening.md says how to fuzz longer and how a finding
# becomes a regression test.
set(COGREC_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzzer runs as a CTest test")

add_library(cogrec_fuzz_support STATIC scratch_tree.cc)
target_include_directories(cogrec_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(cogrec_fuzz_support PRIVATE COGREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# cogrec_add_fuzzer(NAME name SOURCE file LIBS ... CORPUS dir ...)
function(cogrec_add_fuzzer)
  cmake_parse_arguments(ARG "" "NAME;SOURCE" "LIBS;CORPUS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCE})
  target_link_libraries(${ARG_NAME} PRIVATE cogrec_fuzz_support ${ARG_LIBS})
  target_link_options(${ARG_NAME} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  cogrec_sanitize_needs(${ARG_NAME})
  # New inputs go to the first directory (in the build tree), the seeds are only read.
  set(work ${CMAKE_BINARY_DIR}/fuzz/corpus/${ARG_NAME})
  set(findings ${CMAKE_BINARY_DIR}/fuzz/findings)
  file(MAKE_DIRECTORY ${work} ${findings})
  add_test(NAME fuzz.${ARG_NAME}
    COMMAND $<TARGET_FILE:${ARG_NAME}> -seed=1 -max_total_time=${COGREC_FUZZ_SECONDS} -timeout=30
            -rss_limit_mb=3072 -print_final_stats=1 -artifact_prefix=${findings}/${ARG_NAME}-
            ${work} ${ARG_CORPUS})
  set_tests_properties(fuzz.${ARG_NAME} PROPERTIES LABELS "fuzz;sanitize"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
cogrec_add_fuzzer(NAME world_loader_fuzz SOURCE world_loader_fuzz.cc LIBS cogrec_sim
  CORPUS ${PROJECT_SOURCE_DIR}/worlds)
cogrec_add_fuzzer(NAME scenario_loader_fuzz SOURCE scenario_loader_fuzz.cc LIBS cogrec_errand
  CORPUS ${PROJECT_SOURCE_DIR}/scenarios ${seeds}/scenario)
cogrec_add_fuzzer(NAME study_loader_fuzz SOURCE study_loader_fuzz.cc LIBS cogrec_study
  CORPUS ${PROJECT_SOURCE_DIR}/scenarios)
cogrec_add_fuzzer(NAME pcd_reader_fuzz SOURCE pcd_reader_fuzz.cc LIBS cogrec_recognition
  CORPUS ${seeds}/pcd)
cogrec_add_fuzzer(NAME frame_dir_fuzz SOURCE frame_dir_fuzz.cc
  LIBS cogrec_frame_io cogrec_recognition ${OpenCV_LIBS} CORPUS ${seeds}/frame_dir)
cogrec_add_fuzzer(NAME recognizer_fuzz SOURCE recognizer_fuzz.cc LIBS cogrec_recognition
  CORPUS ${seeds}/recognizer)
