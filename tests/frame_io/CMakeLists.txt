cogrec_add_test(NAME preview_test SOURCES preview_test.cc LIBS cogrec_frame_io)
