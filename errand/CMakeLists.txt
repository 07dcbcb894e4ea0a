# The cognitive errand loop (issue 5). The loop itself talks to the robot only through
# core/robot_backend.h and knows nothing of the simulator; scenarios, the evaluator and the run
# report wire it to the test bench.
add_library(cogrec_errand_loop errand_loop.cc)
target_include_directories(cogrec_errand_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_errand_loop PUBLIC cogrec_core cogrec_recognition cogrec_search)

add_library(cogrec_errand
  pictures.cc
  scenario.cc
  scenario_run.cc
  target_in_view.cc
)
target_include_directories(cogrec_errand PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_errand
  PUBLIC cogrec_errand_loop cogrec_core cogrec_search cogrec_sim cogrec_frame_io cogrec_hw_params
    nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  PRIVATE cogrec_hw cogrec_yaml)
target_compile_definitions(cogrec_errand PRIVATE
  COGREC_DEFAULT_DETECTION_MODEL="${PROJECT_SOURCE_DIR}/search/detection_model.yaml"
  COGREC_DEFAULT_OBJECT_MODELS="${CMAKE_BINARY_DIR}/models/object_models.json")
