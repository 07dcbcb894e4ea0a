# The object catalogue's meshes are generated, then committed: see models/README.md.
# cogrec_make_models [output_dir] rewrites models/<name>/<name>.{obj,mtl,png} byte for byte.
add_executable(cogrec_make_models generator/make_models.cc)
target_link_libraries(cogrec_make_models PRIVATE cogrec_core ${OpenCV_LIBS})
target_compile_definitions(cogrec_make_models
  PRIVATE COGREC_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
