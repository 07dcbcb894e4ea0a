#pragma once

#include <CLI/CLI.hpp>

#include "app/command_options.h"

namespace cogrec::app {

// Each subcommand declares its options on `parent` (CommandOptions) and returns the action to run
// when it is chosen.
Action AddRenderCommand(CLI::App* parent);
Action AddRecognizeCommand(CLI::App* parent);
Action AddTrainCommand(CLI::App* parent);
Action AddCalibrateCommand(CLI::App* parent);
Action AddEvaluateCommand(CLI::App* parent);
Action AddEvaluateSegmentationCommand(CLI::App* parent);
Action AddRunCommand(CLI::App* parent);
Action AddRecordCommand(CLI::App* parent);
Action AddStudyCommand(CLI::App* parent);
Action AddSensorStatsCommand(CLI::App* parent);

}  // namespace cogrec::app
