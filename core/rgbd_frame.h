#pragma once

#include <cstdint>
#include <vector>

#include "core/camera_intrinsics.h"
#include "core/pose.h"

namespace cogrec {

// What a Kinect-like sensor hands the robot software, from the simulator or from the hardware
// alike. Images are row-major, width * height pixels, row 0 at the top.
struct RgbdFrame {
  CameraIntrinsics rgb_intrinsics;
  CameraIntrinsics depth_intrinsics;
  // 8-bit RGB, 3 bytes a pixel, on the RGB camera's grid.
  std::vector<std::uint8_t> rgb;
  // Depth registered to the RGB camera [m]; NaN where there is no reading.
  std::vector<float> depth_registered_m;
  // Raw 11-bit disparity on the depth camera's own grid; kNoDisparity where there is no reading.
  std::vector<std::uint16_t> raw_disparity;
  // Metric depth on the depth camera's own grid (unregistered) [m]; NaN where there is no
  // reading. May be empty where only the disparity is known.
  std::vector<float> depth_raw_m;
  // The RGB optical frame C and the depth optical frame D in the world W.
  RigidTransform X_WC = RigidTransform::Identity();
  RigidTransform X_WD = RigidTransform::Identity();
  // When each image was taken [s], on the clock of whoever delivers the frame (the bench's
  // simulated time, ROS time on the robot, the host's steady clock from libfreenect). X_WC and
  // X_WD are the camera poses at these times.
  double rgb_time_s = 0.0;
  double depth_time_s = 0.0;

  static constexpr std::uint16_t kNoDisparity = 2047;
};

}  // namespace cogrec
