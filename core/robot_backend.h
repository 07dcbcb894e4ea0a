#pragma once

#include <memory>
#include <string>

#include "core/pose.h"
#include "core/rgbd_frame.h"

namespace cogrec {

// Result of a base motion. An obstacle or an unreachable goal is an outcome, not an exception.
struct MoveResult {
  enum class Status { kReached, kCollision, kFailed };
  Status status = Status::kFailed;
  // Where the base ended up: the goal when reached, the last free pose otherwise.
  BasePose2d final_pose;
  std::string message;
};

// The one contract between the robot software and a robot: the simulated test bench (sim/) and
// the real robot (hw/) both implement it, and nothing above can tell which one it talks to.
class RobotBackend {
 public:
  virtual ~RobotBackend() = default;
  RobotBackend(const RobotBackend&) = delete;
  RobotBackend& operator=(const RobotBackend&) = delete;

  // Captures one RGB-D frame with intrinsics and the camera poses in the world.
  RgbdFrame Capture() { return DoCapture(); }

  // Drives the base to `goal` in the world frame along a straight path, turning at the end.
  MoveResult MoveBase(const BasePose2d& goal) { return DoMoveBase(goal); }

  // Sets the camera's pan and tilt [rad]. Throws InputError when outside the joint limits.
  void SetPanTilt(double pan_rad, double tilt_rad) { DoSetPanTilt(pan_rad, tilt_rad); }

  BasePose2d base_pose() const { return DoGetBasePose(); }

 protected:
  RobotBackend() = default;
  virtual RgbdFrame DoCapture() = 0;
  virtual MoveResult DoMoveBase(const BasePose2d& goal) = 0;
  virtual void DoSetPanTilt(double pan_rad, double tilt_rad) = 0;
  virtual BasePose2d DoGetBasePose() const = 0;
};

}  // namespace cogrec
