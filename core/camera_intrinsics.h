#pragma once

#include <Eigen/Core>

namespace cogrec {

// The Kinect v1's depth range in its default mode [m]. The specification says 0.8 m, but the
// device reads nearer: the nearest reading of the 53 mOSD captures is 0.464 m, and 1 % of their
// readings under 0.7 m lie under 0.54 m (docs/kinect_model.md, "Near range").
inline constexpr double kKinectMinRangeM = 0.45;
inline constexpr double kKinectMaxRangeM = 4.0;

// Pinhole intrinsics of an image in [px]. The optical frame is x right, y down, z forward.
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;

  // Pixel (u, v) of a point p_C in the optical frame; z must be positive.
  Eigen::Vector2d Project(const Eigen::Vector3d& p_C) const {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }
  // Point in the optical frame at pixel (u, v) and depth z [m].
  Eigen::Vector3d Unproject(double u, double v, double z_m) const {
    return {(u - cx) / fx * z_m, (v - cy) / fy * z_m, z_m};
  }
  double FovHorizontalRad() const;
  double FovVerticalRad() const;
};

}  // namespace cogrec
