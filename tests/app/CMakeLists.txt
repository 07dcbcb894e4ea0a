cogrec_add_test(NAME cli_test SOURCES cli_test.cc
  LIBS cogrec_frame_io ${OpenCV_LIBS} pcl_common pcl_io LABELS slow)
target_include_directories(cli_test PRIVATE ${PCL_INCLUDE_DIRS})
add_dependencies(cli_test cogrec)
cogrec_add_test(NAME recognize_cli_test SOURCES recognize_cli_test.cc
  LIBS nlohmann_json::nlohmann_json ${OpenCV_LIBS} LABELS slow)
add_dependencies(recognize_cli_test cogrec)
cogrec_add_test(NAME train_cli_test SOURCES train_cli_test.cc
  LIBS cogrec_recognition LABELS slow)
add_dependencies(train_cli_test cogrec)
cogrec_add_test(NAME calibrate_cli_test SOURCES calibrate_cli_test.cc
  LIBS cogrec_search cogrec_errand LABELS slow)
add_dependencies(calibrate_cli_test cogrec object_models)
cogrec_add_test(NAME evaluate_cli_test SOURCES evaluate_cli_test.cc
  LIBS cogrec_errand nlohmann_json::nlohmann_json LABELS slow)
add_dependencies(evaluate_cli_test cogrec object_models)
cogrec_add_test(NAME run_cli_test SOURCES run_cli_test.cc
  LIBS nlohmann_json::nlohmann_json LABELS slow)
add_dependencies(run_cli_test cogrec object_models)
cogrec_add_test(NAME bad_input_test SOURCES bad_input_test.cc LABELS slow)
add_dependencies(bad_input_test cogrec)
cogrec_add_test(NAME evaluate_segmentation_cli_test SOURCES evaluate_segmentation_cli_test.cc
  LIBS cogrec_sim nlohmann_json::nlohmann_json ${OpenCV_LIBS} LABELS slow)
add_dependencies(evaluate_segmentation_cli_test cogrec object_models)
target_compile_definitions(evaluate_segmentation_cli_test PRIVATE
  COGREC_TEST_OBJECT_MODELS="${CMAKE_BINARY_DIR}/models/object_models.json")
cogrec_add_test(NAME command_options_test SOURCES command_options_test.cc
  LIBS cogrec_command_options)
# The determinism matrix: runs and studies repeated, across contexts and --jobs (about 40 s).
cogrec_add_test(NAME determinism_test SOURCES determinism_test.cc
  LIBS nlohmann_json::nlohmann_json LABELS slow determinism)
add_dependencies(determinism_test cogrec object_models)
