#include "app/scenario_options.h"

#include "errand/scenario.h"
#include "search/search_params.h"

namespace cogrec::app {

errand::RunOptions ScenarioRunFlags::Options() const {
  errand::RunOptions options = run;
  options.progress = !quiet;
  return options;
}

void DeclareScenarioRunOptions(CommandOptions* options, ScenarioRunFlags* flags) {
  flags->run.models_path = errand::DefaultObjectModelsPath();
  options->Value("scenario", &flags->scenario, "Scenario file, e.g. scenarios/paper_case_study.yaml")
      .Required();
  options
      ->Value("--planner", &flags->run.planner, "Next-best-pose planner instead of the scenario's")
      .OneOf(search::PlannerNames());
  options->Value("--seed", &flags->run.seed,
                 "Seed for physics placement, sensor noise and the random planner; default: the "
                 "scenario's");
  options->GlContext(&flags->run.context);
  options->Value("--models", &flags->run.models_path, "Object models from `cogrec train`")
      .ShowDefault();
  options->Switch("--quiet", &flags->quiet, "No progress lines on stderr");
}

}  // namespace cogrec::app
