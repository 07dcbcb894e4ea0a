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

cogrec_add_test(NAME kinect_registration_test SOURCES kinect_registration_test.cc
  LIBS cogrec_hw_kinect nlohmann_json::nlohmann_json)

# A build without ROS 1, on every machine: the hw block reader, MakeHwBackend and the scenario
# loader compiled from their sources without COGREC_HAVE_ROS (the libraries of this build may
# have it), so that what a robot-less build says is tested where ROS is installed too.
cogrec_add_test(NAME hw_without_ros_test
  SOURCES hw_without_ros_test.cc ${PROJECT_SOURCE_DIR}/hw/hw_params.cc
          ${PROJECT_SOURCE_DIR}/hw/hw_backend.cc ${PROJECT_SOURCE_DIR}/errand/scenario.cc
  LIBS cogrec_errand_loop cogrec_sim cogrec_search cogrec_recognition cogrec_core cogrec_yaml)
target_compile_definitions(hw_without_ros_test PRIVATE
  COGREC_DEFAULT_DETECTION_MODEL="${PROJECT_SOURCE_DIR}/search/detection_model.yaml"
  COGREC_DEFAULT_OBJECT_MODELS="${CMAKE_BINARY_DIR}/models/object_models.json")

# The ROS backend against a real rosmaster on loopback and a test robot node that renders the
# bench's frames (label `ros`; only when the ROS backend is built).
if(COGREC_HAVE_ROS)
  add_library(cogrec_test_robot_bench STATIC ros/robot_bench.cc)
  target_include_directories(cogrec_test_robot_bench PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(cogrec_test_robot_bench PUBLIC cogrec_core PRIVATE cogrec_sim)
  add_executable(test_robot_node ros/test_robot_node.cc)
  # ROS 1's message headers need C++17 (std::allocator<void>::rebind).
  set_target_properties(test_robot_node PROPERTIES CXX_STANDARD 17
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(test_robot_node PRIVATE cogrec_test_robot_bench PkgConfig::ROS1)
  # A master and the test robot node, started and stopped by pid (tests/hw/ros/ros_test_robot.h).
  add_library(cogrec_test_ros_robot STATIC ros/ros_test_robot.cc)
  target_include_directories(cogrec_test_ros_robot PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(cogrec_test_ros_robot PRIVATE
    TEST_ROBOT_NODE="$<TARGET_FILE:test_robot_node>" COGREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(cogrec_test_ros_robot test_robot_node)
  cogrec_add_test(NAME ros_backend_test SOURCES ros_backend_test.cc
    LIBS cogrec_test_ros_robot nlohmann_json::nlohmann_json LABELS ros slow
    PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" RUN_SERIAL TRUE)
  add_dependencies(ros_backend_test cogrec object_models)

  # The backend contract (tests/core/robot_backend_contract.h) on the ROS backend, the camera on
  # ROS topics; and with the camera through libfreenect, run with fakenect's library (what
  # /usr/bin/fakenect sets) on a dump the test writes.
  cogrec_add_test(NAME ros_backend_contract_test SOURCES ros_backend_contract_test.cc
    LIBS cogrec_test_backend_contract cogrec_test_ros_robot cogrec_hw cogrec_sim
         nlohmann_json::nlohmann_json
    LABELS ros PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  cogrec_add_test(NAME freenect_backend_contract_test SOURCES ros_backend_contract_test.cc
    LIBS cogrec_test_backend_contract cogrec_test_ros_robot cogrec_hw cogrec_sim
         nlohmann_json::nlohmann_json
    LABELS ros fakenect PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
    LAUNCHER /usr/bin/env LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/fakenect/)
  target_compile_definitions(freenect_backend_contract_test PRIVATE COGREC_CONTRACT_FREENECT)
  add_dependencies(freenect_backend_contract_test cogrec object_models)
endif()
