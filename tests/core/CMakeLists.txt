cogrec_add_test(NAME yaml_reader_test SOURCES yaml_reader_test.cc LIBS cogrec_core)
