#include "errand/errand_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "core/input_error.h"
#include "recognition/cloud_io.h"
#include "recognition/fusion.h"

namespace cogrec::errand {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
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

// The planned path as the points where it turns; the start cell and the goal are left out.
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
  return corners;
}

// One errand: the search, the fused posteriors and the result so far, a look and a move at a time.
class ErrandRun {
 public:
  ErrandRun(RobotBackend& robot, const recognition::Recognizer& recognizer,
            const ErrandInputs& inputs, const ErrandParams& params, const LookObserver& observer,
            ErrandResult* result)
      : robot_(robot), recognizer_(recognizer), inputs_(inputs), params_(params),
        observer_(observer), result_(*result),
        search_(inputs.world, inputs.target, inputs.camera, inputs.detection, inputs.search,
                robot.base_pose()),
        fusion_(recognizer, params) {}

  void Run() {
    if (search_.status() != search::PlanStatus::kPoseFound) {
      result_.status = search_.status();
      result_.message = search_.message();
      return;
    }
    // The first look: from where the robot stands, the head aimed at the search space's centre.
    search::Action action;
    action.base = robot_.base_pose();
    action.algorithm = inputs_.search.algorithm;
    search::AimAt(inputs_.camera, action.base, search_.space().Center(), &action.pan_rad,
                  &action.tilt_rad);
    next_.motion = "start";
    for (;;) {
      if (!Look(action)) return;
      if (search_.status() == search::PlanStatus::kTargetConfirmed) {
        result_.found = true;
        result_.estimate_W = result_.steps.back().target_estimate_W;
        break;
      }
      const std::optional<search::Action> next = MoveToNextPose();
      if (!next) break;
      action = *next;
    }
    if (result_.status != search::PlanStatus::kBaseFailed) {
      result_.status = search_.status();
      result_.message = search_.message();
    }
  }

 private:
  // Points the head, captures, recognises and updates the search; false when the camera failed.
  bool Look(const search::Action& action) {
    ErrandStep step = next_;
    next_ = ErrandStep{};
    step.pose = static_cast<int>(result_.steps.size()) + 1;
    const HeadResult head =
        robot_.SetPanTilt(action.pan_rad, action.tilt_rad, params_.timeouts.head_s);
    if (head.status != HeadResult::Status::kReached) step.head = head.message;
    step.base = robot_.base_pose();
    step.pan_rad = head.pan_rad;
    step.tilt_rad = head.tilt_rad;

    auto start = Clock::now();
    const std::optional<RgbdFrame> frame = CaptureFrame();
    if (!frame) return false;
    step.capture_ms = MsSince(start);
    step.robot_time_s = frame->rgb_time_s;
    step.X_WC = frame->X_WC;
    step.utility = search_.UtilityOf(frame->X_WC);

    start = Clock::now();
    recognition::RecognitionResult recognition = recognizer_.Recognize(
        recognition::CloudFromFrame(*frame), frame->X_WC, frame->rgb_intrinsics);
    const int best = fusion_.Fuse(&recognition);
    step.recognition_ms = MsSince(start);
    step.objects = static_cast<int>(recognition.objects.size());
    step.boundary_cells =
        static_cast<int>(recognition.observation.occlusion_boundary_cells_W.size());
    if (best >= 0) {
      const ObservedObject& candidate = recognition.observation.objects[best];
      step.target_posterior = candidate.target_posterior;
      step.target_object = candidate.id;
      step.target_estimate_W = candidate.center_W;
    }

    const search::LookSummary summary = search_.Update(action, recognition.observation);
    step.occluded_cells = static_cast<int>(summary.occluded_in_view.size());
    step.remaining_mass = search_.remaining_mass();
    result_.steps.push_back(step);
    if (observer_) observer_({result_.steps.back(), *frame, recognition, search_, summary});
    return true;
  }

  // A frame newer than the last motion; dropped ones retried. None when the camera failed (the
  // result then says why).
  std::optional<RgbdFrame> CaptureFrame() {
    CaptureResult capture;
    for (int attempt = 0; attempt <= params_.max_capture_retries; ++attempt) {
      capture = robot_.Capture();
      if (capture.status == CaptureResult::Status::kOk) return std::move(capture.frame);
      if (capture.status != CaptureResult::Status::kDropped) break;
    }
    result_.status = search::PlanStatus::kCameraFailed;
    result_.message = std::string("camera: ") + ToString(capture.status) + ": " + capture.message;
    return std::nullopt;
  }

  // Plans and drives to the next pose; a goal that fails leaves its pose out and the search
  // takes the next best one from where the base stopped. None when the search or the base ends
  // the run.
  std::optional<search::Action> MoveToNextPose() {
    auto start = Clock::now();
    search::PlanResult plan = search_.PlanNextPose();
    next_.planning_ms = MsSince(start);
    std::string failed;  // the goals that failed on the way to this pose
    while (plan.status == search::PlanStatus::kPoseFound) {
      MoveGoal goal;
      goal.pose = plan.action.base;
      goal.via_xy_W = Corners(search_.grid(), plan);
      goal.timeout_s = params_.timeouts.move_s;
      const MoveResult move = robot_.MoveBase(goal);
      next_.travel_m += move.travel_m;
      next_.motion_s += move.duration_s;
      next_.path_xy_W.insert(next_.path_xy_W.end(), move.stops_xy_W.begin(),
                             move.stops_xy_W.end());
      result_.path_length_m += move.travel_m;
      search_.SetRobotPose(robot_.base_pose());
      if (move.status == MoveResult::Status::kSucceeded) {
        next_.motion = failed.empty() ? "reached" : "reached after " + failed;
        return plan.action;
      }
      failed += std::string(failed.empty() ? "" : "; ") + "a goal " + ToString(move.status) +
                " (" + move.message + ")";
      if (++motion_failures_ >= params_.max_motion_failures) {
        result_.status = search::PlanStatus::kBaseFailed;
        result_.message = "the base failed to move " + std::to_string(motion_failures_) +
                          " times; last: " + ToString(move.status) + ": " + move.message;
        return std::nullopt;
      }
      search_.ExcludeStanding(plan.action);
      start = Clock::now();
      plan = search_.PlanNextPose();
      next_.planning_ms += MsSince(start);
    }
    return std::nullopt;
  }

  RobotBackend& robot_;
  const recognition::Recognizer& recognizer_;
  const ErrandInputs& inputs_;
  const ErrandParams& params_;
  const LookObserver& observer_;
  ErrandResult& result_;
  search::ObjectSearch search_;
  FusedPosteriors fusion_;
  // What the next look's step knows before it is taken: how the base got there.
  ErrandStep next_;
  int motion_failures_ = 0;
};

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
  if (!timeouts.IsValid(error)) {
    *error = "timeouts." + *error;
    return false;
  }
  if (max_capture_retries < 0) {
    *error = "max_capture_retries: must be zero or positive";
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
  try {
    ErrandRun(robot, recognizer, inputs, params, observer, &result).Run();
  } catch (const RobotError& e) {
    result.found = false;
    result.estimate_W.reset();
    result.status = search::PlanStatus::kRobotFailed;
    result.message = e.what();
  }
  return result;
}

}  // namespace cogrec::errand
