#include "core/robot_backend.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "core/input_error.h"

namespace cogrec {
namespace {

constexpr double kLimitSlackRad = 1e-9;

std::string Degrees(double rad) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f deg", rad * 180.0 / M_PI);
  return text;
}

}  // namespace

bool MotionTimeouts::IsValid(std::string* error) const {
  for (const auto& [name, value] : {std::pair{"move_s", move_s}, std::pair{"head_s", head_s}}) {
    if (!(value > 0.0)) {
      char text[96];
      std::snprintf(text, sizeof(text), "%s: must be positive, got %g", name, value);
      *error = text;
      return false;
    }
  }
  return true;
}

bool HeadLimits::Contains(double pan_rad, double tilt_rad) const {
  return pan_rad >= pan_min_rad - kLimitSlackRad && pan_rad <= pan_max_rad + kLimitSlackRad &&
         tilt_rad >= tilt_min_rad - kLimitSlackRad && tilt_rad <= tilt_max_rad + kLimitSlackRad;
}

const char* ToString(CaptureResult::Status status) {
  switch (status) {
    case CaptureResult::Status::kOk: return "ok";
    case CaptureResult::Status::kTimeout: return "timeout";
    case CaptureResult::Status::kDropped: return "dropped";
    case CaptureResult::Status::kDeviceLost: return "device lost";
  }
  return "?";
}

const char* ToString(MoveResult::Status status) {
  switch (status) {
    case MoveResult::Status::kSucceeded: return "succeeded";
    case MoveResult::Status::kAborted: return "aborted";
    case MoveResult::Status::kPreempted: return "preempted";
    case MoveResult::Status::kRejected: return "rejected";
    case MoveResult::Status::kTimedOut: return "timed out";
  }
  return "?";
}

CaptureResult RobotBackend::Capture(const CaptureRequest& request) {
  COGREC_CHECK(request.timeout_s >= 0.0, "RobotBackend::Capture: timeout_s must not be negative");
  return DoCapture(request);
}

MoveResult RobotBackend::MoveBase(const MoveGoal& goal) {
  COGREC_CHECK(std::isfinite(goal.pose.x_m) && std::isfinite(goal.pose.y_m) &&
                   std::isfinite(goal.pose.yaw_rad),
               "RobotBackend::MoveBase: the goal pose must be finite");
  COGREC_CHECK(goal.timeout_s > 0.0, "RobotBackend::MoveBase: timeout_s must be positive");
  return DoMoveBase(goal);
}

std::string HeadStoppedMessage(const HeadResult& result, double pan_rad, double tilt_rad,
                               double timeout_s) {
  char within[32];
  std::snprintf(within, sizeof(within), "%.1f s", timeout_s);
  return "the head stopped at pan " + Degrees(result.pan_rad) + ", tilt " +
         Degrees(result.tilt_rad) + " for pan " + Degrees(pan_rad) + ", tilt " +
         Degrees(tilt_rad) + " within " + within;
}

HeadResult RobotBackend::SetPanTilt(double pan_rad, double tilt_rad, double timeout_s) {
  const HeadLimits limits = head_limits();
  COGREC_CHECK(limits.Contains(pan_rad, tilt_rad),
               "RobotBackend::SetPanTilt: pan " + Degrees(pan_rad) + ", tilt " +
                   Degrees(tilt_rad) + " is outside the head's limits (pan [" +
                   Degrees(limits.pan_min_rad) + ", " + Degrees(limits.pan_max_rad) +
                   "], tilt [" + Degrees(limits.tilt_min_rad) + ", " +
                   Degrees(limits.tilt_max_rad) + "])");
  COGREC_CHECK(timeout_s > 0.0, "RobotBackend::SetPanTilt: timeout_s must be positive");
  return DoSetPanTilt(pan_rad, tilt_rad, timeout_s);
}

}  // namespace cogrec
