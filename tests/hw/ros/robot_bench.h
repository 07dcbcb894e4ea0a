#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/camera_intrinsics.h"
#include "core/pose.h"
#include "core/robot_backend.h"

namespace cogrec::testing {

// The test bench as the ROS test robot needs it, behind a header free of sim/ (the node is
// built as C++17 for ROS 1's headers): the world's start pose, the head's limits and each
// look's rendered frame. Frame k is the bench's capture k, as on SimBackend.
class RobotBench {
 public:
  RobotBench(const std::string& world_path, unsigned seed);
  ~RobotBench();

  BasePose2d start() const;
  double start_pan_rad() const;
  double start_tilt_rad() const;
  HeadLimits limits() const;
  CameraIntrinsics rgb_intrinsics() const;

  struct View {
    std::vector<std::uint8_t> rgb;     // 8-bit RGB
    std::vector<float> depth_m;        // registered to RGB, NaN for none
    CameraIntrinsics K;                // RGB (and registered depth)
    RigidTransform X_BC = RigidTransform::Identity();  // RGB optical frame in the base frame
  };
  View Render(const BasePose2d& base, double pan_rad, double tilt_rad);
  // The RGB and the depth optical frame in the base frame for a head pose.
  RigidTransform X_BC(double pan_rad, double tilt_rad) const;
  RigidTransform X_BD(double pan_rad, double tilt_rad) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cogrec::testing
