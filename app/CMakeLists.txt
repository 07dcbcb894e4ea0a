# How a subcommand declares its options (flags, help, ranges, errors that name the flag).
add_library(cogrec_command_options STATIC command_options.cc)
target_include_directories(cogrec_command_options PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_command_options PUBLIC CLI11::CLI11 cogrec_core cogrec_sim)

# The `cogrec` command line: one subcommand a file.
add_executable(cogrec
  calibrate_command.cc
  evaluate_command.cc
  evaluate_segmentation_command.cc
  main.cc
  record_command.cc
  recognize_command.cc
  render_command.cc
  rendered_views.cc
  run_command.cc
  scenario_options.cc
  sensor_stats_command.cc
  study_command.cc
  train_command.cc
)
target_include_directories(cogrec PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec PRIVATE cogrec_command_options cogrec_sim cogrec_frame_io cogrec_recognition cogrec_training
  CLI11::CLI11 ${OpenCV_LIBS})
target_link_libraries(cogrec PRIVATE cogrec_errand cogrec_study cogrec_study_report)
target_link_libraries(cogrec PRIVATE cogrec_hw_kinect cogrec_depth_sources nlohmann_json::nlohmann_json)

# The object models `cogrec run` uses by default: trained on the test bench by `cogrec train`
# (3 distances x 16 azimuths x 2 lights, about 20 s on two cores), again whenever the binary, the
# catalogue or the training world change.
set(COGREC_OBJECT_MODELS ${CMAKE_BINARY_DIR}/models/object_models.json)
add_custom_command(OUTPUT ${COGREC_OBJECT_MODELS}
  COMMAND cogrec train --world ${PROJECT_SOURCE_DIR}/worlds/homemate_room.yaml
    --out ${COGREC_OBJECT_MODELS}
  DEPENDS cogrec ${PROJECT_SOURCE_DIR}/models/catalogue.yaml
    ${PROJECT_SOURCE_DIR}/worlds/homemate_room.yaml
  COMMENT "Training the object models on the test bench (cogrec train)"
  VERBATIM)
add_custom_target(object_models ALL DEPENDS ${COGREC_OBJECT_MODELS})
