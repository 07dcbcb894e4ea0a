cogrec_add_test(NAME scenario_test SOURCES scenario_test.cc LIBS cogrec_errand)
