cogrec_add_test(NAME yaml_reader_test SOURCES yaml_reader_test.cc LIBS cogrec_yaml)
cogrec_add_test(NAME atomic_output_test SOURCES atomic_output_test.cc LIBS cogrec_core)
