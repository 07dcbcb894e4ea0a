cogrec_add_test(NAME cloud_io_test SOURCES cloud_io_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME segmentation_test SOURCES segmentation_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME segmentation_score_test SOURCES segmentation_score_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME mosd_test SOURCES mosd_test.cc LIBS cogrec_recognition LABELS real_data)
cogrec_add_test(NAME floor_obstacles_test SOURCES floor_obstacles_test.cc
  LIBS cogrec_recognition cogrec_sim LABELS slow)
cogrec_add_test(NAME occlusion_boundary_test SOURCES occlusion_boundary_test.cc
  LIBS cogrec_recognition)
cogrec_add_test(NAME scene_builder_test SOURCES scene_builder_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME polygon_test SOURCES polygon_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME fusion_test SOURCES fusion_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME features_test SOURCES features_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME model_training_test SOURCES model_training_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME recognizer_test SOURCES recognizer_test.cc LIBS cogrec_recognition cogrec_sim LABELS slow)
cogrec_add_test(NAME contexts_test SOURCES contexts_test.cc LIBS cogrec_recognition cogrec_sim
  LABELS slow)
cogrec_add_test(NAME adaptive_confidence_test SOURCES adaptive_confidence_test.cc
  LIBS cogrec_recognition)
cogrec_add_test(NAME adaptive_confidence_render_test SOURCES adaptive_confidence_render_test.cc
  LIBS cogrec_recognition cogrec_sim cogrec_training LABELS slow)
cogrec_add_test(NAME glued_cup_test SOURCES glued_cup_test.cc LIBS cogrec_recognition cogrec_sim
  LABELS slow)
