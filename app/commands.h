#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace cogrec::app {

// Each subcommand registers its flags on `parent` and returns the action to run when chosen.
// Actions return the process exit status; bad input is thrown as InputError.
using Action = std::function<int()>;

Action AddRenderCommand(CLI::App* parent);
Action AddRecognizeCommand(CLI::App* parent);
Action AddTrainCommand(CLI::App* parent);
Action AddCalibrateCommand(CLI::App* parent);
Action AddEvaluateCommand(CLI::App* parent);
Action AddRunCommand(CLI::App* parent);

}  // namespace cogrec::app
