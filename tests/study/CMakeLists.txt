# Tests of study/ (issue 13).
cogrec_add_test(NAME study_report_test SOURCES study_report_test.cc statistics_test.cc
  LIBS cogrec_study_report nlohmann_json::nlohmann_json ${OpenCV_LIBS})
