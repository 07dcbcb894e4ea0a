# Object search (paper section 3): Ω, Ψ, occlusion, detection model, belief, next best pose,
# navigation and planners. Depends on cogrec_core and Eigen only, so it is tested without rendering;
# its YAML files are read through cogrec_yaml, linked privately.
add_library(cogrec_search
  action_space.cc
  belief_update.cc
  camera_model.cc
  detection_model.cc
  navigation.cc
  object_search.cc
  occlusion.cc
  planner.cc
  search_params.cc
  search_space.cc
  search_world.cc
  utility.cc
)
target_include_directories(cogrec_search PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/cogrec>)
# Its headers use std::span.
target_compile_features(cogrec_search PUBLIC cxx_std_20)
target_link_libraries(cogrec_search PUBLIC cogrec_core Eigen3::Eigen PRIVATE cogrec_yaml)
