#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/robot_backend.h"
#include "sim/test_bench.h"

namespace cogrec::sim {

// How fast the simulated robot moves, for its clock: a motion, a head turn and a capture take
// the time they would on a robot like the HomeMate.
struct SimBackendParams {
  double base_speed_mps = 0.3;        // straight legs [m/s]
  double base_turn_rate_radps = 1.0;  // turning in place [rad/s]
  double head_rate_radps = 1.5;       // each head joint [rad/s]
  double head_settle_s = 0.2;         // after the head stops, before it reports [s]

  bool IsValid(std::string* error) const;
};

// The simulated robot: the RobotBackend contract on the test bench. The base moves kinematically
// along the search's path (straight legs, holding its heading, turning at the goal) and stops at
// furniture (kAborted) or when the goal's timeout runs out on the simulated clock (kTimedOut);
// the head reaches any angle within the URDF's limits; captures are rendered Kinect frames at the
// Kinect's frame clock (30 Hz), the first one after the last motion. Ground truth is not
// reachable through this interface: the evaluator reads it from the TestBench.
class SimBackend final : public RobotBackend {
 public:
  // Starts at `start`, or at the world's robot start pose; `bench` must outlive the backend.
  // Throws InputError when the start pose puts the base inside furniture or params are invalid.
  explicit SimBackend(TestBench* bench, std::optional<BasePose2d> start = std::nullopt,
                      const SimBackendParams& params = {});

  double pan_rad() const { return pan_rad_; }
  double tilt_rad() const { return tilt_rad_; }
  // The ground-truth labels of the last capture (for the evaluator and tests).
  const std::vector<std::uint16_t>& last_labels() const { return last_labels_; }

 protected:
  CaptureResult DoCapture(const CaptureRequest& request) override;
  MoveResult DoMoveBase(const MoveGoal& goal) override;
  HeadResult DoSetPanTilt(double pan_rad, double tilt_rad, double timeout_s) override;
  BasePose2d DoGetBasePose() const override { return base_; }
  HeadLimits DoGetHeadLimits() const override;
  CameraCalibration DoGetCameraCalibration() const override;
  double DoGetTime() const override { return time_s_; }

 private:
  // One straight leg from base_ to `goal` within `time_left_s`; false when it stopped short.
  bool DriveLeg(const BasePose2d& goal, double time_left_s, MoveResult* result);

  TestBench* bench_;
  SimBackendParams params_;
  BasePose2d base_;
  double pan_rad_ = 0.0;
  double tilt_rad_ = 0.0;
  // The simulated clock [s], when the last motion ended and the last frame's time.
  double time_s_ = 0.0;
  double motion_end_s_ = 0.0;
  std::optional<double> last_frame_s_;
  std::vector<std::uint16_t> last_labels_;
};

}  // namespace cogrec::sim
