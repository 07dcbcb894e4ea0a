cogrec_add_test(NAME object_training_test SOURCES object_training_test.cc
  LIBS cogrec_training LABELS slow)
