# Tests of study/ (issue 13).
cogrec_add_test(NAME study_report_test SOURCES statistics_test.cc LIBS cogrec_study_report)
