# Recognition front end: organized clouds, contexts (table planes), the cell octree and
# displacement-based segmentation. PCL and OpenCV stay inside this folder.
find_package(PCL 1.13 REQUIRED COMPONENTS common io sample_consensus search kdtree segmentation
             surface filters)

add_library(cogrec_recognition
  adaptive_confidence.cc
  sensor_model.cc
  baseline_pipeline.cc
  cloud_io.cc
  contexts.cc
  floor_obstacles.cc
  front_end.cc
  fusion.cc
  geometric_features.cc
  colour_features.cc
  sift_features.cc
  feature_models.cc
  model_training.cc
  occlusion_boundary.cc
  recognizer.cc
  scene_builder.cc
  octree.cc
  polygon.cc
  segmentation.cc
  segmentation_score.cc
  mosd.cc
)
target_link_libraries(cogrec_recognition PUBLIC cogrec_core PRIVATE ${PCL_LIBRARIES})
target_include_directories(cogrec_recognition SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_features(cogrec_recognition PUBLIC cxx_std_20)
target_compile_definitions(cogrec_recognition PRIVATE ${PCL_DEFINITIONS})
# Colour clustering and SIFT (OpenCV) and the object model files (JSON).
target_link_libraries(cogrec_recognition PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
