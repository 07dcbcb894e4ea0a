#pragma once

#include <string>

#include "app/command_options.h"
#include "errand/scenario_run.h"

namespace cogrec::app {

// The options `cogrec run` and `cogrec record` share: the scenario and how it runs.
struct ScenarioRunFlags {
  std::string scenario;
  errand::RunOptions run;  // --planner, --seed, --context, --models
  bool quiet = false;

  // `run` with progress lines unless --quiet.
  errand::RunOptions Options() const;
};

// Declares SCENARIO, --planner, --seed, --context, --models and --quiet.
void DeclareScenarioRunOptions(CommandOptions* options, ScenarioRunFlags* flags);

}  // namespace cogrec::app
