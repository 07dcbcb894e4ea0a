# Randomized occlusion studies (issue 13): generated worlds, paired planner comparisons, the
# paper's Fig. 10, in parallel on one machine and as Slurm job arrays (docs/studies.md).

# The report: statistics and summaries over a study directory's trials.jsonl. It reads only
# JSON lines and writes summaries and plots; it simulates nothing.
add_library(cogrec_study_report
  report.cc
  report_input.cc
  report_summary.cc
  statistics.cc
  trials_file.cc
)
target_include_directories(cogrec_study_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_study_report PUBLIC cogrec_core PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(cogrec_study_report PRIVATE
  COGREC_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot-study")

# The runner: study files, the world generator, findability from rendered labels, trials.
add_library(cogrec_study
  findability.cc
  planning_trial.cc
  study_file.cc
  study_runner.cc
  trial_runner.cc
  world_generator.cc
)
target_include_directories(cogrec_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_study
  PUBLIC cogrec_errand cogrec_sim cogrec_search cogrec_yaml nlohmann_json::nlohmann_json
  PRIVATE cogrec_training cogrec_study_report)
