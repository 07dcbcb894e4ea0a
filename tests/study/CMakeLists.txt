# Tests of study/ (issue 13).
cogrec_add_test(NAME world_generator_test SOURCES world_generator_test.cc LIBS cogrec_study
  LABELS slow)
cogrec_add_test(NAME study_cli_test SOURCES study_cli_test.cc
  LIBS nlohmann_json::nlohmann_json LABELS slow)
add_dependencies(study_cli_test cogrec object_models)
cogrec_add_test(NAME planning_trial_test SOURCES planning_trial_test.cc LIBS cogrec_study)
cogrec_add_test(NAME trials_file_test SOURCES trials_file_test.cc LIBS cogrec_study_report)
cogrec_add_test(NAME study_report_test SOURCES study_report_test.cc statistics_test.cc
  LIBS cogrec_study_report nlohmann_json::nlohmann_json ${OpenCV_LIBS})

# A study as a Slurm job array on a private single-node cluster equals a local run (needs root,
# slurm-wlm and munge; skipped without). A script, not a target: `ninja` (all) builds the cogrec
# binary and the object_models it runs with.
add_test(NAME slurm_study_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_study_test.sh $<TARGET_FILE:cogrec>
    ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_study_test PROPERTIES LABELS "slurm;slow" TIMEOUT 600
  SKIP_RETURN_CODE 77)
