cogrec_add_test(NAME cloud_io_test SOURCES cloud_io_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME segmentation_test SOURCES segmentation_test.cc LIBS cogrec_recognition)
cogrec_add_test(NAME mosd_test SOURCES mosd_test.cc LIBS cogrec_recognition LABELS real_data)
cogrec_add_test(NAME floor_obstacles_test SOURCES floor_obstacles_test.cc
  LIBS cogrec_recognition cogrec_sim LABELS slow)
