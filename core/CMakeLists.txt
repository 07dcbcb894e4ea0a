# Shared value types (frame, intrinsics, poses), the robot backend interface and strict YAML reading.
add_library(cogrec_core
  atomic_output.cc
  camera_intrinsics.cc
  depth_registration.cc
  input_error.cc
  robot_backend.cc
  yaml_reader.cc
)
target_include_directories(cogrec_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/cogrec>)
target_link_libraries(cogrec_core PUBLIC Eigen3::Eigen yaml-cpp)
