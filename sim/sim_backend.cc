#include "sim/sim_backend.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

double AngleBetween(double a_rad, double b_rad) {
  return std::abs(std::remainder(b_rad - a_rad, 2.0 * M_PI));
}

}  // namespace

bool SimBackendParams::IsValid(std::string* error) const {
  if (!(base_speed_mps > 0.0)) {
    *error = "base_speed_mps: must be positive";
  } else if (!(base_turn_rate_radps > 0.0)) {
    *error = "base_turn_rate_radps: must be positive";
  } else if (!(head_rate_radps > 0.0)) {
    *error = "head_rate_radps: must be positive";
  } else if (!(head_settle_s >= 0.0)) {
    *error = "head_settle_s: must be zero or positive";
  } else {
    return true;
  }
  return false;
}

SimBackend::SimBackend(TestBench* bench, std::optional<BasePose2d> start,
                       const SimBackendParams& params)
    : bench_(bench), params_(params) {
  std::string error;
  if (!params_.IsValid(&error)) throw InputError("sim backend: " + error);
  const RobotConfig& robot = bench_->world().robot;
  base_ = start.value_or(BasePose2d{robot.start_x_m, robot.start_y_m, robot.start_yaw_rad});
  if (bench_->physics().BaseCollides(base_)) {
    std::ostringstream where;
    where.precision(2);
    where << std::fixed << "(" << base_.x_m << ", " << base_.y_m << ")";
    throw InputError("robot base at " + where.str() +
                     " would stand inside furniture or a wall; choose a free pose");
  }
  pan_rad_ = robot.start_pan_rad;
  tilt_rad_ = robot.start_tilt_rad;
}

CaptureResult SimBackend::DoCapture(const CaptureRequest& request) {
  // The Kinect streams at its frame rate; a capture takes the first frame that starts after the
  // last motion (or after the previous frame) and returns once it has been read out.
  const double period_s = 1.0 / bench_->kinect().params().frame_rate_hz;
  double earliest_s = request.after_last_motion ? motion_end_s_ : time_s_;
  if (last_frame_s_) earliest_s = std::max(earliest_s, *last_frame_s_ + period_s);
  const double frame_s = std::ceil(earliest_s / period_s - 1e-9) * period_s;

  SimFrame frame = bench_->Capture(base_, pan_rad_, tilt_rad_);
  last_labels_ = std::move(frame.labels);
  CaptureResult result;
  result.status = CaptureResult::Status::kOk;
  result.frame = std::move(frame.frame);
  result.frame.rgb_time_s = frame_s;
  result.frame.depth_time_s = frame_s;
  last_frame_s_ = frame_s;
  time_s_ = std::max(time_s_, frame_s + period_s);
  return result;
}

bool SimBackend::DriveLeg(const BasePose2d& goal, double time_left_s, MoveResult* result) {
  const double length_m = std::hypot(goal.x_m - base_.x_m, goal.y_m - base_.y_m);
  const double turn_s = AngleBetween(base_.yaw_rad, goal.yaw_rad) / params_.base_turn_rate_radps;
  const double drive_s = length_m / params_.base_speed_mps;
  BasePose2d target = goal;
  const bool in_time = drive_s + turn_s <= time_left_s;
  if (!in_time) {
    // Out of time on this leg: drive as far as the time allows and stop, heading unchanged.
    const double t = std::clamp(time_left_s / std::max(drive_s, 1e-12), 0.0, 1.0);
    target = {base_.x_m + t * (goal.x_m - base_.x_m), base_.y_m + t * (goal.y_m - base_.y_m),
              base_.yaw_rad};
  }
  const BaseMotion motion = bench_->physics().MoveBase(base_, target);
  const double driven_m =
      std::hypot(motion.final_pose.x_m - base_.x_m, motion.final_pose.y_m - base_.y_m);
  result->travel_m += driven_m;
  result->duration_s +=
      driven_m / params_.base_speed_mps +
      (motion.reached && in_time ? turn_s : 0.0);
  result->stops_xy_W.emplace_back(motion.final_pose.x_m, motion.final_pose.y_m);
  base_ = motion.final_pose;
  if (!motion.reached) {
    result->status = MoveResult::Status::kAborted;
    result->message = motion.message;
    return false;
  }
  if (!in_time) {
    result->status = MoveResult::Status::kTimedOut;
    return false;
  }
  return true;
}

MoveResult SimBackend::DoMoveBase(const MoveGoal& goal) {
  MoveResult result;
  // The search's path: straight legs to each turning point holding the heading, then the goal.
  std::vector<BasePose2d> legs;
  for (const Eigen::Vector2d& via : goal.via_xy_W) legs.push_back({via.x(), via.y(), 0.0});
  legs.push_back(goal.pose);
  bool going = true;
  for (std::size_t k = 0; k < legs.size() && going; ++k) {
    if (k + 1 < legs.size()) legs[k].yaw_rad = base_.yaw_rad;
    going = DriveLeg(legs[k], goal.timeout_s - result.duration_s, &result);
  }
  if (going) result.status = MoveResult::Status::kSucceeded;
  if (result.status == MoveResult::Status::kTimedOut) {
    std::ostringstream text;
    text.precision(1);
    text << std::fixed << "the goal was not reached within its timeout of " << goal.timeout_s
         << " s";
    result.message = text.str();
  }
  result.final_pose = base_;
  time_s_ += result.duration_s;
  motion_end_s_ = time_s_;
  return result;
}

HeadResult SimBackend::DoSetPanTilt(double pan_rad, double tilt_rad, double timeout_s) {
  HeadResult result;
  const double move_s =
      std::max(std::abs(pan_rad - pan_rad_), std::abs(tilt_rad - tilt_rad_)) /
      params_.head_rate_radps;
  const bool moves = move_s > 0.0;
  result.duration_s = moves ? move_s + params_.head_settle_s : 0.0;
  if (result.duration_s > timeout_s) {
    // Stopped where it got to when the time ran out.
    const double t = timeout_s / result.duration_s;
    pan_rad_ += t * (pan_rad - pan_rad_);
    tilt_rad_ += t * (tilt_rad - tilt_rad_);
    result.duration_s = timeout_s;
    result.status = HeadResult::Status::kNotReached;
  } else {
    pan_rad_ = pan_rad;
    tilt_rad_ = tilt_rad;
    result.status = HeadResult::Status::kReached;
  }
  result.pan_rad = pan_rad_;
  result.tilt_rad = tilt_rad_;
  if (result.status == HeadResult::Status::kNotReached) {
    result.message = HeadStoppedMessage(result, pan_rad, tilt_rad, timeout_s);
  }
  time_s_ += result.duration_s;
  if (moves) motion_end_s_ = time_s_;
  return result;
}

HeadLimits SimBackend::DoGetHeadLimits() const {
  return bench_->robot().head_limits();
}

CameraCalibration SimBackend::DoGetCameraCalibration() const {
  const KinectModel& kinect = bench_->kinect();
  CameraCalibration calibration;
  calibration.rgb = kinect.rgb_intrinsics();
  calibration.depth = kinect.depth_intrinsics();
  calibration.min_range_m = kinect.params().MinRangeM();
  calibration.max_range_m = kinect.params().MaxRangeM();
  return calibration;
}

}  // namespace cogrec::sim
