# The Kinect driver replayed through Debian's fakenect (label `fakenect`); skipped when fakenect
# is not installed.
add_executable(freenect_replay_probe freenect_replay_probe.cc)
target_link_libraries(freenect_replay_probe PRIVATE cogrec_hw_freenect nlohmann_json::nlohmann_json)
set_target_properties(freenect_replay_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

cogrec_add_test(NAME freenect_replay_test SOURCES freenect_replay_test.cc
  LIBS cogrec_hw_kinect cogrec_errand nlohmann_json::nlohmann_json LABELS fakenect slow
  PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
target_compile_definitions(freenect_replay_test PRIVATE
  FREENECT_REPLAY_PROBE="$<TARGET_FILE:freenect_replay_probe>")
add_dependencies(freenect_replay_test cogrec object_models freenect_replay_probe)
