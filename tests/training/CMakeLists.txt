cogrec_add_test(NAME object_training_test SOURCES object_training_test.cc
  LIBS cogrec_training LABELS slow)
cogrec_add_test(NAME part_merge_test SOURCES part_merge_test.cc
  LIBS cogrec_training cogrec_errand LABELS slow)
add_dependencies(part_merge_test object_models)
cogrec_add_test(NAME sensor_models_agree_test SOURCES sensor_models_agree_test.cc
  LIBS cogrec_training)
cogrec_add_test(NAME clutter_views_test SOURCES clutter_views_test.cc
  LIBS cogrec_training LABELS slow)
cogrec_add_test(NAME model_cut_test SOURCES model_cut_test.cc
  LIBS cogrec_training cogrec_errand LABELS slow)
add_dependencies(model_cut_test object_models)
