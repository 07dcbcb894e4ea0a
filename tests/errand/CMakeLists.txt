cogrec_add_test(NAME scenario_test SOURCES scenario_test.cc LIBS cogrec_errand)
cogrec_add_test(NAME errand_run_test SOURCES errand_run_test.cc LIBS cogrec_errand LABELS slow)
add_dependencies(errand_run_test object_models)
cogrec_add_test(NAME search_inputs_test SOURCES search_inputs_test.cc LIBS cogrec_errand)
