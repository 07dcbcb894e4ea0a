#pragma once

#include <cstring>
#include <functional>
#include <initializer_list>
#include <string>
#include <utility>

#include <CLI/CLI.hpp>

namespace cogrec::app {

// Each subcommand registers its flags on `parent` and returns the action to run when chosen.
// Actions return the process exit status; bad input is thrown as InputError.
using Action = std::function<int()>;

// An IsValid message of a params struct ("TrainingParams.distances_m: must ...") with its field
// named by the flag that sets it ("--distances: must ..."); unchanged when no field matches.
inline std::string InFlagTerms(const std::string& error,
                               std::initializer_list<std::pair<const char*, const char*>> fields) {
  for (const auto& [field, flag] : fields) {
    if (error.rfind(field, 0) == 0) return flag + error.substr(std::strlen(field));
  }
  return error;
}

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
