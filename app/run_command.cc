#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/scenario_options.h"
#include "errand/scenario.h"
#include "errand/scenario_run.h"

namespace cogrec::app {
namespace {

struct RunFlags {
  ScenarioRunFlags scenario;
  std::string out;
};

int RunRun(const RunFlags& flags) {
  errand::RunOptions options = flags.scenario.Options();
  options.out_dir = flags.out;
  // The scenario, its world and every name in them are checked before anything is rendered.
  const errand::Scenario scenario = errand::LoadScenario(flags.scenario.scenario);
  const errand::RunOutcome outcome = errand::RunScenario(scenario, options);
  const errand::ErrandResult& r = outcome.result;
  if (r.found) {
    std::printf("found %s after %zu poses at (%.3f, %.3f, %.3f) m", scenario.target.c_str(),
                r.steps.size(), r.estimate_W->x(), r.estimate_W->y(), r.estimate_W->z());
    if (outcome.error_m) std::printf(", %.3f m from the truth", *outcome.error_m);
    std::printf("\n");
  } else {
    std::printf("%s not found after %zu poses: %s\n", scenario.target.c_str(), r.steps.size(),
                r.message.c_str());
  }
  std::printf("report: %s/report.md (result.json, pictures); %.2f s\n", flags.out.c_str(),
              outcome.wall_time_s);
  // A robot that failed (camera, transforms) ended the run early: the report holds the looks
  // so far, the exit status says it did not complete.
  if (r.status == search::PlanStatus::kCameraFailed ||
      r.status == search::PlanStatus::kRobotFailed) {
    std::fprintf(stderr, "cogrec run: the robot failed: %s\n", r.message.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

Action AddRunCommand(CLI::App* run) {
  auto flags = std::make_shared<RunFlags>();
  auto options = std::make_shared<CommandOptions>(run);
  DeclareScenarioRunOptions(options.get(), &flags->scenario);
  options->Value("--out", &flags->out, "Report directory (written whole or not at all)")
      .Required();
  run->footer(
      "Runs the errand on the simulated robot: look, recognise, share the observation with the "
      "search, move to the next best pose, until the target's posterior reaches the scenario's "
      "confirmation threshold or the budget or the belief runs out. One progress line per pose "
      "on stderr. Writes DIR/result.json, DIR/report.md, DIR/trajectory.png and per pose "
      "DIR/pose_NN_rgb.png (segments, target candidate), _depth.png and _map.png (belief, "
      "occluded area, objects, field of view). With `backend: hw` the scenario runs on the real "
      "robot (docs/hardware.md). Exit status 0 when the run completed, found or not; 1 when the "
      "robot failed (camera, transforms), with the report of the looks so far.");
  return CheckedAction(options, [flags] { return RunRun(*flags); });
}

}  // namespace cogrec::app
