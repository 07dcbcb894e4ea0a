#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "errand/errand_loop.h"
#include "errand/scenario.h"
#include "recognition/feature_models.h"
#include "search/camera_model.h"
#include "search/search_world.h"
#include "sim/catalogue.h"
#include "sim/gl/gl_context.h"
#include "sim/robot_model.h"
#include "sim/test_bench.h"

namespace cogrec::errand {

// A scenario run on the simulated robot: the test bench of the scenario's world, the SimBackend,
// the recognizer with trained models, the errand loop, and afterwards the evaluator, which alone
// reads ground truth from the bench.

// What the search knows, from the world file, the catalogue and the URDF (the search never reads
// sim/): tables with their ids in world-file order, the target's contexts from the catalogue's
// found_on, the head kinematics, limits and field of view.
search::SearchWorld SearchWorldOf(const sim::WorldConfig& world);
search::TargetPrior TargetPriorOf(const sim::WorldConfig& world, const sim::Catalogue& catalogue,
                                  const std::string& target);
search::CameraModel CameraModelOf(const sim::RobotModel& robot, const CameraIntrinsics& rgb,
                                  double min_range_m, double max_range_m);
// The camera model of the bench's robot and Kinect, for ground truth beside a run (the head's
// URDF limits, the Kinect's intrinsics and range).
search::CameraModel CameraModelOf(const sim::TestBench& bench);
// The camera model of a running robot: the head's kinematics from the URDF, its joint limits and
// the camera's calibration as the backend reports them.
search::CameraModel CameraModelOf(const sim::RobotModel& robot, const RobotBackend& backend);

struct RunOptions {
  std::optional<std::string> planner;  // overrides the scenario's
  std::optional<unsigned> seed;        // overrides the scenario's
  sim::GlContextKind context = sim::GlContextKind::kOsmesa;
  std::string models_path;  // object models from `cogrec train`
  // Models already read (a study reads them once per process); models_path is then not read.
  const recognition::ObjectModelSet* models = nullptr;
  // A bench already built from the scenario's world (Scenario::world, light scale applied) with
  // the run's seed (a study's, which the planners of a world share): the run restarts its frames
  // at 0 and is then the run a bench of its own would give; a bench of another world file, light
  // or seed is an InputError. Null: the run starts its own. Must outlive the run.
  sim::TestBench* bench = nullptr;
  // Report directory, written whole or not at all; empty writes none.
  std::string out_dir;
  // One line per pose on stderr.
  bool progress = false;
  // Called after each look with its record (the frame as the backend delivered it), after the
  // report's own observer; `cogrec record` writes the frames from it.
  LookObserver on_look;
};

struct RunOutcome {
  ErrandResult result;
  std::string planner;
  unsigned seed = 0;
  std::optional<Eigen::Vector3d> truth_W;  // the target's centre, when it is in the world
  std::optional<double> error_m;           // |estimate - truth| when found and present
  double wall_time_s = 0.0;                // the whole run, report included
  nlohmann::json json;                     // result.json
};

// Runs `scenario`. Throws InputError on bad options or files (models missing, a planner name
// unknown), GlContextError when the GL context cannot start.
RunOutcome RunScenario(const Scenario& scenario, const RunOptions& options);

}  // namespace cogrec::errand
