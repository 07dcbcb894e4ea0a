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
