cogrec_add_test(NAME sensor_stats_test SOURCES sensor_stats_test.cc LIBS cogrec_sensor_stats)
cogrec_add_test(NAME sensor_fidelity_test SOURCES sensor_fidelity_test.cc
  LIBS cogrec_depth_sources cogrec_training LABELS slow real_data)
