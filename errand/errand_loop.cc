#include "errand/errand_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/input_error.h"
#include "recognition/cloud_io.h"
#include "recognition/fusion.h"

namespace cogrec::errand {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

const char* ToString(MoveResult::Status status) {
  switch (status) {
    case MoveResult::Status::kReached: return "reached";
    case MoveResult::Status::kCollision: return "collision";
    case MoveResult::Status::kFailed: return "failed";
  }
  return "?";
}

// Carries each physical object's posteriors from look to look and writes the fused target
// posterior into the observation the search gets.
class FusedPosteriors {
 public:
  FusedPosteriors(const recognition::Recognizer& recognizer, const ErrandParams& params)
      : tracker_(recognizer.models()->names(), params.tracker),
        candidate_min_posterior_(params.candidate_min_posterior) {
    const std::vector<std::string>& names = tracker_.objects();
    target_ = static_cast<int>(std::find(names.begin(), names.end(), recognizer.target()) -
                               names.begin());
  }

  // Updates the tracks with this look's likelihoods and rewrites best_match, best_posterior and
  // target_posterior of every observed object; returns the index of the most likely target
  // among the objects, or -1.
  int Fuse(recognition::RecognitionResult* result) {
    std::vector<ObservedObject> boxes;
    std::vector<recognition::FeatureLikelihoods> likelihoods;
    for (const recognition::RecognizedObject& object : result->objects) {
      boxes.push_back(result->observation.objects[object.id - 1]);
      likelihoods.push_back(object.likelihoods);
    }
    const std::vector<int> tracks = tracker_.Update(boxes, likelihoods);
    int best = -1;
    double best_posterior = 0.0;
    for (std::size_t k = 0; k < result->objects.size(); ++k) {
      recognition::RecognizedObject& object = result->objects[k];
      const recognition::TrackedCandidate& track = tracker_.track(tracks[k]);
      object.posteriors = track.posteriors;
      object.best_model = static_cast<int>(
          std::max_element(track.posteriors.begin(), track.posteriors.end()) -
          track.posteriors.begin());
      ObservedObject& observed = result->observation.objects[object.id - 1];
      observed.best_match = tracker_.objects()[object.best_model];
      observed.best_posterior = track.posteriors[object.best_model];
      // Non-candidates keep their small posterior: the search lowers their cells by it.
      observed.target_posterior = track.posteriors[target_];
      observed.candidate = observed.target_posterior >= candidate_min_posterior_;
      if (observed.candidate && observed.target_posterior > best_posterior) {
        best_posterior = observed.target_posterior;
        best = static_cast<int>(k);
      }
    }
    return best;
  }

 private:
  recognition::CandidateTracker tracker_;
  double candidate_min_posterior_;
  int target_ = -1;
};

// The planned path as the points where it turns, then the goal; the start cell is left out.
std::vector<Eigen::Vector2d> Corners(const search::OccupancyGrid2d& grid,
                                     const search::PlanResult& plan) {
  std::vector<Eigen::Vector2d> corners;
  const std::vector<int>& cells = plan.path.cells;
  for (std::size_t k = 1; k + 1 < cells.size(); ++k) {
    const Eigen::Vector2d a = grid.CellCenter(cells[k - 1]), b = grid.CellCenter(cells[k]),
                          c = grid.CellCenter(cells[k + 1]);
    const Eigen::Vector2d u = b - a, v = c - b;
    if (std::abs(u.x() * v.y() - u.y() * v.x()) > 1e-9) corners.push_back(b);
  }
  corners.push_back({plan.action.base.x_m, plan.action.base.y_m});
  return corners;
}

}  // namespace

bool ErrandParams::IsValid(std::string* error) const {
  if (!(candidate_min_posterior >= 0.0 && candidate_min_posterior < 1.0)) {
    *error = "candidate_min_posterior: must be in [0, 1)";
    return false;
  }
  if (max_motion_failures < 1) {
    *error = "max_motion_failures: must be at least 1";
    return false;
  }
  return tracker.IsValid(error);
}

ErrandResult RunErrand(RobotBackend& robot, const recognition::Recognizer& recognizer,
                       const ErrandInputs& inputs, const ErrandParams& params,
                       const LookObserver& observer) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("errand params: " + error);
  if (!recognizer.models() || recognizer.target() != inputs.target.name) {
    throw InputError("errand: the recognizer must have object models and '" + inputs.target.name +
                     "' as its target");
  }
  ErrandResult result;
  search::ObjectSearch search(inputs.world, inputs.target, inputs.camera, inputs.detection,
                              inputs.search, robot.base_pose());
  if (search.status() != search::PlanStatus::kPoseFound) {
    result.status = search.status();
    result.message = search.message();
    return result;
  }
  FusedPosteriors fusion(recognizer, params);

  // The first look: from where the robot stands, the head aimed at the search space's centre.
  search::Action action;
  action.base = robot.base_pose();
  action.algorithm = inputs.search.algorithm;
  search::AimAt(inputs.camera, action.base, search.space().Center(), &action.pan_rad,
                &action.tilt_rad);
  std::string motion = "start";
  double travel_m = 0.0, planning_ms = 0.0;
  std::vector<Eigen::Vector2d> path_xy_W;
  int motion_failures = 0;
  for (;;) {
    ErrandStep step;
    step.pose = static_cast<int>(result.steps.size()) + 1;
    step.motion = motion;
    step.travel_m = travel_m;
    step.path_xy_W = path_xy_W;
    step.planning_ms = planning_ms;
    robot.SetPanTilt(action.pan_rad, action.tilt_rad);
    step.base = robot.base_pose();
    step.pan_rad = action.pan_rad;
    step.tilt_rad = action.tilt_rad;

    auto start = Clock::now();
    const RgbdFrame frame = robot.Capture();
    step.capture_ms = MsSince(start);
    step.X_WC = frame.X_WC;
    step.utility = search.UtilityOf(frame.X_WC);

    start = Clock::now();
    recognition::RecognitionResult recognition =
        recognizer.Recognize(recognition::CloudFromFrame(frame), frame.X_WC, frame.rgb_intrinsics);
    const int best = fusion.Fuse(&recognition);
    step.recognition_ms = MsSince(start);
    step.objects = static_cast<int>(recognition.objects.size());
    step.boundary_cells = static_cast<int>(recognition.observation.occlusion_boundary_cells_W.size());
    if (best >= 0) {
      const ObservedObject& candidate = recognition.observation.objects[best];
      step.target_posterior = candidate.target_posterior;
      step.target_object = candidate.id;
      step.target_estimate_W = candidate.center_W;
    }

    const search::LookSummary summary = search.Update(action, recognition.observation);
    step.occluded_cells = static_cast<int>(summary.occluded_in_view.size());
    step.remaining_mass = search.remaining_mass();
    result.steps.push_back(step);
    if (observer) observer({result.steps.back(), frame, recognition, search, summary});

    if (search.status() == search::PlanStatus::kTargetConfirmed) {
      result.found = true;
      result.estimate_W = step.target_estimate_W;
      break;
    }
    start = Clock::now();
    search::PlanResult plan = search.PlanNextPose();
    planning_ms = MsSince(start);
    // Drive the planned path's waypoints, then turn to the pose; a blocked way is reported and
    // the search plans again from where the base stopped.
    travel_m = 0.0;
    path_xy_W.clear();
    motion.clear();
    while (plan.status == search::PlanStatus::kPoseFound && motion.empty()) {
      const std::vector<Eigen::Vector2d> waypoints = Corners(search.grid(), plan);
      MoveResult move;
      move.status = MoveResult::Status::kReached;
      for (std::size_t w = 0; w < waypoints.size() && move.status == MoveResult::Status::kReached;
           ++w) {
        const BasePose2d from = robot.base_pose();
        BasePose2d goal = plan.action.base;
        if (w + 1 < waypoints.size()) {
          goal.x_m = waypoints[w].x();
          goal.y_m = waypoints[w].y();
          goal.yaw_rad = from.yaw_rad;
        }
        move = robot.MoveBase(goal);
        travel_m += std::hypot(move.final_pose.x_m - from.x_m, move.final_pose.y_m - from.y_m);
        path_xy_W.emplace_back(move.final_pose.x_m, move.final_pose.y_m);
      }
      search.SetRobotPose(robot.base_pose());
      if (move.status == MoveResult::Status::kReached) {
        motion = ToString(move.status);
        break;
      }
      if (++motion_failures >= params.max_motion_failures) {
        result.status = search::PlanStatus::kBaseFailed;
        result.message = "the base failed to move " + std::to_string(motion_failures) +
                         " times; last: " + move.message;
        result.path_length_m += travel_m;
        return result;
      }
      start = Clock::now();
      plan = search.PlanNextPose();
      planning_ms += MsSince(start);
    }
    result.path_length_m += travel_m;
    if (plan.status != search::PlanStatus::kPoseFound) break;
    action = plan.action;
  }
  result.status = search.status();
  result.message = search.message();
  return result;
}

}  // namespace cogrec::errand
