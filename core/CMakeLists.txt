# Shared value types (frame, intrinsics, poses) and the robot backend interface: Eigen alone.
add_library(cogrec_core
  atomic_output.cc
  camera_intrinsics.cc
  depth_registration.cc
  input_error.cc
  robot_backend.cc
)
target_include_directories(cogrec_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/cogrec>)
target_link_libraries(cogrec_core PUBLIC Eigen3::Eigen)

# Strict YAML reading (core/yaml_reader.h), apart so that yaml-cpp stays out of the public link
# interface of core and search: the libraries that load YAML files link it PRIVATE.
add_library(cogrec_yaml yaml_reader.cc)
target_link_libraries(cogrec_yaml PUBLIC cogrec_core yaml-cpp)
