# Object model training: renders catalogue objects on the test bench and fits their likelihood
# models with the recognizer. The only folder that sees both sim/ and recognition/.
add_library(cogrec_training
  detection_calibration.cc
  object_training.cc
  clutter_views.cc
  solo_views.cc
)
target_include_directories(cogrec_training PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_training PUBLIC cogrec_sim cogrec_recognition cogrec_search)
