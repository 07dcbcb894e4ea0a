# The `cogrec` command line: one subcommand a file.
add_executable(cogrec
  calibrate_command.cc
  main.cc
  recognize_command.cc
  render_command.cc
  train_command.cc
)
target_include_directories(cogrec PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec PRIVATE cogrec_sim cogrec_frame_io cogrec_recognition cogrec_training
  CLI11::CLI11 ${OpenCV_LIBS})
