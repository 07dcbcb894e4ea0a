# The real robot's parts. cogrec_hw_kinect: the Kinect v1's disparity model, registration file and
# libfreenect's fakenect dump format (no libfreenect needed, so `cogrec record` can write dumps);
# cogrec_hw_freenect: the Kinect through libfreenect. Both link cogrec_core only.
add_library(cogrec_hw_kinect
  fakenect_dump.cc
  kinect_registration.cc
)
target_include_directories(cogrec_hw_kinect PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_hw_kinect PUBLIC cogrec_core PRIVATE nlohmann_json::nlohmann_json)

pkg_check_modules(FREENECT REQUIRED IMPORTED_TARGET libfreenect)
add_library(cogrec_hw_freenect freenect_camera.cc)
target_link_libraries(cogrec_hw_freenect PUBLIC cogrec_hw_kinect
  PRIVATE PkgConfig::FREENECT Threads::Threads ${CMAKE_DL_LIBS})

# The robot's base, head and camera through ROS 1 (optional: built when Debian's ROS 1 packages
# are there, as scripts/install-deps installs them). cogrec_hw_params: a scenario's hw block;
# cogrec_hw: MakeHwBackend, which says so when ROS was not found.
add_library(cogrec_hw_params hw_params.cc)
target_link_libraries(cogrec_hw_params PUBLIC cogrec_core cogrec_yaml)

option(COGREC_WITH_ROS "Build the ROS 1 backend when ROS 1 is found" ON)
if(COGREC_WITH_ROS)
  pkg_check_modules(ROS1 QUIET IMPORTED_TARGET GLOBAL
    roscpp actionlib tf2_ros sensor_msgs move_base_msgs geometry_msgs std_msgs)
endif()
add_library(cogrec_hw hw_backend.cc)
target_link_libraries(cogrec_hw PUBLIC cogrec_hw_params cogrec_core)
if(ROS1_FOUND)
  message(STATUS "ROS 1 found: building the ROS backend (cogrec_hw_ros)")
  add_library(cogrec_hw_ros ros_backend.cc)
  # ROS 1's generated message headers use std::allocator<void>::rebind, gone in C++20.
  set_target_properties(cogrec_hw_ros PROPERTIES CXX_STANDARD 17)
  target_link_libraries(cogrec_hw_ros PUBLIC cogrec_hw_params cogrec_core
    PRIVATE cogrec_hw_freenect PkgConfig::ROS1)
  target_link_libraries(cogrec_hw PRIVATE cogrec_hw_ros)
  target_compile_definitions(cogrec_hw_params PRIVATE COGREC_HAVE_ROS)
  target_compile_definitions(cogrec_hw PRIVATE COGREC_HAVE_ROS)
  set(COGREC_HAVE_ROS ON CACHE INTERNAL "The ROS 1 backend is built")
else()
  message(STATUS "ROS 1 not found: no ROS backend; a scenario with backend: hw says so")
  set(COGREC_HAVE_ROS OFF CACHE INTERNAL "The ROS 1 backend is built")
endif()
