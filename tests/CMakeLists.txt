# Tests mirror the source tree: tests/core for core/, tests/sim for sim/, ...
# Labels: `slow` (renders or simulates for more than a few seconds), `real_data` (reads ../shared),
# `fakenect` (replays a Kinect dump through Debian's fakenect), `ros` (a ROS master and a test robot),
# `install` (an installed tree and a consumer project), `determinism` (the same input repeated, on
# both GL contexts and with one or two study workers: byte-identical results, timings aside).
# `sanitize` (the subset that scripts/test-sanitized runs built with AddressSanitizer and
# UndefinedBehaviorSanitizer: at least one binary for every library, the unit tests rather than the
# slow end-to-end ones, and the CLI's bad-input table, which drives every loader through the
# program; docs/hardening.md).
set(COGREC_SANITIZE_SUBSET
  yaml_reader_test atomic_output_test
  preview_test
  world_config_test catalogue_test robot_model_test physics_world_test kinect_model_test
  kinect_params_test parallel_rows_test renderer_test
  search_geometry_test search_occlusion_test search_detection_model_test search_navigation_test
  search_belief_test search_planner_test search_planner_regression_test
  cloud_io_test segmentation_test segmentation_score_test occlusion_boundary_test
  scene_builder_test polygon_test fusion_test features_test model_training_test
  adaptive_confidence_test contexts_test
  sensor_stats_test
  scenario_test search_inputs_test pictures_test
  sensor_models_agree_test
  trials_file_test study_report_test world_generator_test planning_trial_test
  command_options_test bad_input_test
  hw_without_ros_test)
add_subdirectory(core)
add_subdirectory(frame_io)
add_subdirectory(sim)
add_subdirectory(search)
add_subdirectory(recognition)
add_subdirectory(sensor_stats)
add_subdirectory(errand)
add_subdirectory(training)
add_subdirectory(study)
add_subdirectory(app)
add_subdirectory(hw)
add_subdirectory(install)
