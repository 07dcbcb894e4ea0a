# Statistics of a depth sensor's output (quantisation, noise and its correlation, holes, shadows,
# flying pixels), taken alike on real captures and on rendered frames to compare the two.
# The statistics need core and Eigen alone; reading PCDs and frame directories sits beside them.
add_library(cogrec_sensor_stats sensor_stats.cc)
target_include_directories(cogrec_sensor_stats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_sensor_stats PUBLIC cogrec_core)

add_library(cogrec_depth_sources depth_sources.cc)
target_link_libraries(cogrec_depth_sources
  PUBLIC cogrec_sensor_stats PRIVATE cogrec_recognition cogrec_frame_io)
