# Frame directories on disk (PNG, PCD, JSON): written by the bench, read by recognition and replay.
add_library(cogrec_frame_io frame_dir.cc preview.cc)
target_include_directories(cogrec_frame_io PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(cogrec_frame_io
  PUBLIC cogrec_core nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  PRIVATE pcl_common pcl_io)
