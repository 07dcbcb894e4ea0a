#pragma once

#include <optional>
#include <string>

#include "errand/errand_loop.h"
#include "hw/hw_params.h"
#include "recognition/recognizer.h"
#include "search/search_params.h"
#include "sim/world_config.h"

namespace cogrec::errand {

// One errand run: the world, what to fetch, how to search and the budget (docs/scenarios.md).
struct Scenario {
  std::string file;
  std::string name;         // the file's stem unless given
  sim::WorldConfig world;   // loaded and validated, with light_scale and seed applied
  std::string target;       // a catalogue model; it need not be in the world (a "cup absent" run)
  bool target_in_world = false;
  double light_scale = 1.0;  // multiplies every light of the world and its ambient level
  unsigned seed = 1;
  search::SearchParams search;  // planner, its params and the stop rules (max_poses = budget)
  recognition::RecognizerParams recognition;
  std::string detection_model_path;  // the search's detection table d(c, s)
  // `backend: sim` (the test bench) or `hw` (the real robot, with the `hw:` block). The world
  // file is the robot's map either way: its room, tables and the robot's URDF.
  enum class Backend { kSim, kHw };
  Backend backend = Backend::kSim;
  std::optional<hw::HwBackendParams> hw;
};

// The detection table a scenario uses when it names none: the provisional one of this source
// tree (search/detection_model_provisional.yaml).
std::string DefaultDetectionModelPath();
// The object models the build trains (`ninja -C build object_models`), used when none are given.
std::string DefaultObjectModelsPath();

// The errand loop's params for `scenario`: its hw block's motion timeouts on the robot, the
// defaults on the bench.
ErrandParams ErrandParamsOf(const Scenario& scenario);

// Loads and validates a scenario and the world it names. Throws InputError naming the file, the
// key and the rule (unknown key, unknown target or planner, missing world file, ...) before
// anything is simulated or rendered. `backend: hw` on a build without the ROS 1 backend is such
// an error.
Scenario LoadScenario(const std::string& path);

}  // namespace cogrec::errand
