#pragma once

#include <memory>

#include "core/robot_backend.h"
#include "hw/hw_params.h"

namespace cogrec::hw {

// The real robot through ROS 1 (roscpp): the base as move_base action goals, its pose from TF
// (map -> base_link), the head as std_msgs/Float64 commands with its reached angles from
// joint_states, the camera from the standard topics (RGB, depth registered to RGB, camera_info;
// the camera pose from TF at the image's time) or from libfreenect. The robot's clock is ROS time.
// One per process (roscpp has one node a process).
class RosBackend final : public RobotBackend {
 public:
  // Connects to the master, the move_base action server and the camera (its first camera_info),
  // each within params.connect_timeout_s, and reads the base's first pose. Throws InputError
  // naming what did not answer (no master at URI, no action server, no camera_info on TOPIC, no
  // transform map -> base_link) or invalid params.
  RosBackend(const HwBackendParams& params, const HeadLimits& limits);
  ~RosBackend() override;

 protected:
  CaptureResult DoCapture(const CaptureRequest& request) override;
  MoveResult DoMoveBase(const MoveGoal& goal) override;
  HeadResult DoSetPanTilt(double pan_rad, double tilt_rad, double timeout_s) override;
  BasePose2d DoGetBasePose() const override;
  HeadLimits DoGetHeadLimits() const override;
  CameraCalibration DoGetCameraCalibration() const override;
  double DoGetTime() const override;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cogrec::hw
