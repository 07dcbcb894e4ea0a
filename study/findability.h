#pragma once

#include <optional>
#include <string>

#include "core/pose.h"
#include "sim/test_bench.h"

namespace cogrec::study {

// When the target counts as findable: enough of it in view, with depth, from a reachable pose.
struct FindabilityParams {
  // Of the target's pixels when drawn alone from the same camera, those the scene leaves visible.
  double min_visible_fraction = 0.5;
  // Visible target pixels on the RGB grid [px].
  int min_visible_px = 400;
  // Reachable standing cells tried, spread over all of them.
  int max_poses_tried = 48;

  bool IsValid(std::string* error) const;
};

// One pose the ground truth tried: the base facing the target, the head aimed at its centre.
struct TargetView {
  BasePose2d base;
  double pan_rad = 0.0, tilt_rad = 0.0;
  int visible_px = 0, unoccluded_px = 0;
  double distance_m = 0.0;  // optical centre to the target's centre
  double visible_fraction() const {
    return unoccluded_px > 0 ? static_cast<double>(visible_px) / unoccluded_px : 0.0;
  }
};

struct Findability {
  bool findable = false;
  int poses_tried = 0;
  // The view that shows most of the target within the depth range (none when no reachable pose
  // sees it at all).
  std::optional<TargetView> best;
};

// Works out from rendered labels whether `target` can be seen in the bench's settled world: the
// reachable standing cells of the search's action space around the target's table (the robot's
// radius, the room, the tables; from the robot's start), each with the base facing the target and
// the head aimed at it within the joint limits. Leaves the bench's frame sequence untouched.
// Throws InputError when the world has no such target.
Findability EvaluateFindability(sim::TestBench* bench, const std::string& target,
                                const std::string& target_table, const FindabilityParams& params);

}  // namespace cogrec::study
