# The `cogrec` command line: one subcommand a file.
add_executable(cogrec
  main.cc
  render_command.cc
)
target_include_directories(cogrec PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec PRIVATE cogrec_sim cogrec_frame_io CLI11::CLI11)
