#pragma once

#include <memory>
#include <optional>

#include "core/robot_backend.h"
#include "sim/test_bench.h"

namespace cogrec::sim {

// The simulated robot: the RobotBackend contract on the test bench. The base moves kinematically
// and stops at furniture; captures are rendered Kinect frames. Ground truth is not reachable
// through this interface: the evaluator reads it from the TestBench.
class SimBackend final : public RobotBackend {
 public:
  // Starts at `start`, or at the world's robot start pose; `bench` must outlive the backend.
  // Throws InputError when the start pose puts the base inside furniture.
  explicit SimBackend(TestBench* bench, std::optional<BasePose2d> start = std::nullopt);

  double pan_rad() const { return pan_rad_; }
  double tilt_rad() const { return tilt_rad_; }
  // The ground-truth labels of the last capture (for the evaluator and tests).
  const std::vector<std::uint16_t>& last_labels() const { return last_labels_; }

 protected:
  RgbdFrame DoCapture() override;
  MoveResult DoMoveBase(const BasePose2d& goal) override;
  void DoSetPanTilt(double pan_rad, double tilt_rad) override;
  BasePose2d DoGetBasePose() const override { return base_; }

 private:
  TestBench* bench_;
  BasePose2d base_;
  double pan_rad_ = 0.0;
  double tilt_rad_ = 0.0;
  std::vector<std::uint16_t> last_labels_;
};

}  // namespace cogrec::sim
