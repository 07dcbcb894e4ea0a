#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "core/rgbd_frame.h"
#include "core/robot_backend.h"
#include "recognition/recognizer.h"
#include "search/object_search.h"

namespace cogrec::errand {

// The cognitive errand loop (paper section 4): look, recognise, share the observation with the
// search, update the belief, choose the next pose, move, look again. It talks to the robot only
// through RobotBackend, so the same loop drives the test bench and the real robot; it never reads
// ground truth.

// What the search knows of the world and the robot, and how it searches.
struct ErrandInputs {
  search::SearchWorld world;
  search::TargetPrior target;  // target.name is the recognizer's target
  search::CameraModel camera;
  search::DetectionModel detection;
  search::SearchParams search;
};

struct ErrandParams {
  // Objects whose fused target posterior is below this are shared with the search as "not the
  // target", with that posterior (the belief lowers their cells by it, down to
  // search.belief.not_target_floor); above it they are candidates whose posterior the belief
  // takes as the mass of their cells.
  double candidate_min_posterior = 0.05;
  // Carrying each physical object's posterior from look to look (paper section 2.3).
  recognition::CandidateTrackerParams tracker;
  // Base motions that may fail (aborted, rejected, preempted or timed out) before the run ends;
  // after each the search leaves that pose out and takes the next best one.
  int max_motion_failures = 3;
  // How long a base goal and the head's settling may take.
  MotionTimeouts timeouts;
  // Dropped frames retried per look before the run ends with the camera failed.
  int max_capture_retries = 2;

  bool IsValid(std::string* error) const;
};

// One pose of the run: where the robot looked from and what it learned.
struct ErrandStep {
  int pose = 0;  // 1 for the start pose
  BasePose2d base;
  // The head as it reported after settling.
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  std::string head = "reached";  // or why it did not reach the command
  // When the look's images were taken, on the robot's clock [s].
  double robot_time_s = 0.0;
  RigidTransform X_WC = RigidTransform::Identity();  // the camera as the frame reports it
  // u(s) = sum p(c) d(c, s) of this look before it was taken.
  double utility = 0.0;
  // The best fused target posterior of this look's objects (0 when none), and that object's id
  // in the recognizer's output (0 when none).
  double target_posterior = 0.0;
  int target_object = 0;
  Eigen::Vector3d target_estimate_W = Eigen::Vector3d::Zero();
  int objects = 0;         // segmented objects in this look
  int occluded_cells = 0;  // Ω cells in view that this look could not see (occluded area)
  int boundary_cells = 0;  // recognition's occlusion boundary cells
  double remaining_mass = 1.0;  // after this look
  double travel_m = 0.0;        // base path driven to reach this pose
  // Where the base stopped after each straight motion on the way here (x, y in W [m]).
  std::vector<Eigen::Vector2d> path_xy_W;
  std::string motion;           // "start", "reached" or why the base stopped short
  double motion_s = 0.0;        // the robot's time driving here [s]
  double capture_ms = 0.0, recognition_ms = 0.0, planning_ms = 0.0;
};

struct ErrandResult {
  bool found = false;
  // kTargetConfirmed when found; otherwise why the search ended (budget, mass, no pose, ...) or
  // the robot failed (kBaseFailed, kCameraFailed, kRobotFailed), with the steps so far.
  search::PlanStatus status = search::PlanStatus::kPoseFound;
  std::string message;
  std::optional<Eigen::Vector3d> estimate_W;  // the confirmed target's box centre
  std::vector<ErrandStep> steps;
  double path_length_m = 0.0;
};

// Everything about one look, for reports and viewers; valid during the callback only.
struct LookRecord {
  const ErrandStep& step;
  const RgbdFrame& frame;
  const recognition::RecognitionResult& recognition;  // observation with fused posteriors
  const search::ObjectSearch& search;                  // after the belief update
  const search::LookSummary& summary;
};
using LookObserver = std::function<void(const LookRecord&)>;

// Runs one errand from the robot's current base pose: the first look aims the head at the centre
// of the search space; later poses are the planner's. Stops when a candidate's fused posterior
// reaches inputs.search.stop.confirmation_threshold, or when the search ends otherwise (budget,
// remaining probability, no reachable pose), the base fails to move max_motion_failures times,
// the camera delivers no frame (timeout, device lost, too many dropped frames) or the robot
// throws RobotError; a failed robot is the result's status, the steps so far kept.
// `recognizer` must have models and inputs.target.name as its target. Throws InputError for
// invalid params or a recognizer without the target.
ErrandResult RunErrand(RobotBackend& robot, const recognition::Recognizer& recognizer,
                       const ErrandInputs& inputs, const ErrandParams& params = {},
                       const LookObserver& observer = {});

}  // namespace cogrec::errand
