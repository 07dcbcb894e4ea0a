#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "errand/scenario.h"
#include "recognition/feature_models.h"
#include "sim/gl/gl_context.h"
#include "sim/test_bench.h"
#include "study/planning_trial.h"
#include "study/study_file.h"

namespace cogrec::study {

// Runs the trials of one world: draws the world from its seed (another draw when the physics
// rejects one), writes it as DIR/worlds/wNNNNN/world.yaml with a scenario.yaml beside it, works out
// from rendered labels whether the target can be seen, then runs each planner asked for on that
// world, from those files, so that `cogrec run .../scenario.yaml --planner P` reruns a trial
// alone. Each finished trial is one JSON object (docs/studies.md, "trials.jsonl").
class TrialRunner {
 public:
  // `models` must outlive the runner.
  TrialRunner(const StudyConfig& study, std::string out_dir,
              const recognition::ObjectModelSet* models, sim::GlContextKind context);
  ~TrialRunner();

  using Emit = std::function<void(const nlohmann::json& trial)>;
  // Runs the planners `planners` (indices into study.planners) on world `world` and emits each
  // trial as it ends. A trial that cannot run is emitted with its "error"; nothing is thrown for
  // it.
  void RunWorld(int world, const std::vector<int>& planners, const Emit& emit);

  // The directory of world `world`'s files.
  static std::string WorldDir(const std::string& out_dir, int world);

 private:
  const WorldGenerator& GeneratorFor(const WorldKey& key);
  // What a planning-only trial knows of the settled world of `bench` (study/planning_trial.h),
  // every planner's the same.
  PlanningTrialInputs PlanningInputs(const errand::Scenario& scenario, const sim::TestBench& bench,
                                     const WorldKey& key, double light_scale) const;
  // One trial of `planner`, its results written into `line`: planning only on the world's
  // inputs, or the full errand on the world's bench.
  void RunPlanningOnly(PlanningTrialInputs inputs, int planner, nlohmann::json* line) const;
  void RunFull(const errand::Scenario& scenario, sim::TestBench* bench, int planner,
               nlohmann::json* line) const;
  std::string Relative(std::string message) const;

  const StudyConfig& study_;
  std::string out_dir_;
  const recognition::ObjectModelSet* models_;
  sim::GlContextKind context_;
  FootprintCache footprints_;  // the study's, for the generators
  std::map<std::pair<int, int>, std::unique_ptr<WorldGenerator>> generators_;
};

// A trial's line before it runs: who it is, with every result false or 0 (docs/studies.md).
nlohmann::json TrialHead(const StudyConfig& study, const WorldKey& key, int planner);

// The trial index of (world, planner).
inline int TrialIndex(const StudyConfig& study, int world, int planner) {
  return world * static_cast<int>(study.planners.size()) + planner;
}

}  // namespace cogrec::study
