# cogrec_add_test(NAME name SOURCES a.cc ... LIBS lib ... [LABELS slow real_data ...]
#                 [PROPERTIES NAME VALUE ...] [LAUNCHER command arg ...])
# Builds one GoogleTest binary and registers each of its tests with CTest. Tests run from the
# source tree root so that worlds/ and models/ resolve; COGREC_SHARED_DIR points at ../shared.
# LAUNCHER: the binary is started through this command, for listing its tests and running them.
function(cogrec_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS;PROPERTIES;LAUNCHER" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  if(ARG_NAME IN_LIST COGREC_SANITIZE_SUBSET)
    list(APPEND ARG_LABELS sanitize)
    cogrec_sanitize_needs(${ARG_NAME})
  endif()
  if(ARG_LAUNCHER)
    # gtest_discover_tests reads it when called.
    set_target_properties(${ARG_NAME} PROPERTIES CROSSCOMPILING_EMULATOR "${ARG_LAUNCHER}")
  endif()
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  # Tests include each other's helpers as "tests/...".
  target_include_directories(${ARG_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # A list-valued ENVIRONMENT does not survive gtest_discover_tests: the paths also reach the code
  # as compile definitions.
  target_compile_definitions(${ARG_NAME} PRIVATE COGREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 COGREC_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  set(properties ENVIRONMENT "COGREC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  list(APPEND properties ${ARG_PROPERTIES})
  # Test names start with the binary's name, so `ctest -R search_` picks a folder's tests.
  gtest_discover_tests(${ARG_NAME}
    TEST_PREFIX "${ARG_NAME}."
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ${properties}
    DISCOVERY_TIMEOUT 60)
  if(ARG_LABELS)
    # The labels are set on the discovered tests by a script of their own that CTest reads after
    # gtest_discover_tests' list: through its PROPERTIES every label after the first was read as
    # a property name and lost.
    set(labels_script "${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}_labels.cmake")
    file(WRITE "${labels_script}"
      "if(${ARG_NAME}_TESTS)\n"
      "  set_tests_properties(\${${ARG_NAME}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\")\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_script}")
  endif()
endfunction()
include(GoogleTest)
