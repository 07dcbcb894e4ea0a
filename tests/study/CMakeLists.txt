# Tests of study/ (issue 13).
cogrec_add_test(NAME world_generator_test SOURCES world_generator_test.cc LIBS cogrec_study
  LABELS slow)
cogrec_add_test(NAME study_cli_test SOURCES study_cli_test.cc
  LIBS nlohmann_json::nlohmann_json LABELS slow)
add_dependencies(study_cli_test cogrec object_models)
cogrec_add_test(NAME study_report_test SOURCES study_report_test.cc statistics_test.cc
  LIBS cogrec_study_report nlohmann_json::nlohmann_json ${OpenCV_LIBS})
