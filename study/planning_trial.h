#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "search/object_search.h"
#include "sim/test_bench.h"

namespace cogrec::study {

// A trial with planning only (docs/studies.md, "Planning only"): the search and its planner as a
// full trial runs them, without rendering or recognition. Each look is what recognition would
// report from the camera given the true boxes (search::SynthesizeObservation: bare table in view,
// the boxes whose centre or top centre is in view and unhidden), and the target, when its box is
// among them, is recognised with the detection model's rate for its distance, viewing angle and
// the light. Look k of a trial draws one uniform number from the trial's seed whether or not the
// target is in view, so every planner of a world meets the same draws. A recognised target is
// confirmed at once (posterior 1); a target in view but not recognised is reported as another
// object (posterior 0), as recognition would. No other object is ever taken for the target. The
// base reaches each planned pose along its planned path.

struct PlanningTrialInputs {
  search::SearchWorld world;
  search::TargetPrior target;
  search::CameraModel camera;
  search::DetectionModel detection;
  search::SearchParams search;  // planner, stop rules and the random planner's seed
  BasePose2d start;
  std::vector<search::Box3d> boxes;  // every object as it rests
  int target_box = -1;               // index into boxes; -1 when the world has no target
  double light = 1.0;                // the illumination each look measures, 0..1
  std::uint64_t seed = 0;            // the detection draws
};

struct PlanningTrialResult {
  bool found = false;
  search::PlanStatus status = search::PlanStatus::kPoseFound;
  std::string message;
  int poses = 0;  // looks, the first included
  double path_length_m = 0.0;
  std::optional<Eigen::Vector3d> estimate_W;  // the confirmed box's centre
  double observation_ms = 0.0, planning_ms = 0.0;
};

// Runs one search to its end: a look from the start with the head aimed at the search space's
// centre, then the planner's poses until the target is confirmed or the search stops (budget,
// remaining probability, no reachable pose). Throws InputError for invalid search params.
PlanningTrialResult RunPlanningTrial(const PlanningTrialInputs& inputs);

// The objects of a settled bench world as boxes: each model's mesh bounds carried by its resting
// pose, the box turned by the pose's yaw and wrapped around the turned bounds (an object that
// toppled gets the box of its corners). *target_box is the last object of model `target` (the one
// the ground truth takes), or -1.
std::vector<search::Box3d> TrueBoxes(const sim::TestBench& bench, const std::string& target,
                                     int* target_box);

}  // namespace cogrec::study
