#pragma once

#include <string>

#include "core/pose.h"
#include "core/robot_backend.h"

namespace cogrec::sim {

// The robot's kinematics, read from its URDF with urdfdom: the base, the pan and tilt joints and
// the Kinect's optical frames. Camera extrinsics come only from here.
class RobotModel {
 public:
  // Throws InputError naming the file when the URDF cannot be read or parsed, lacks a required link
  // or joint (base_link, pan_joint, tilt_joint, camera_rgb_optical_frame,
  // camera_depth_optical_frame), pan_joint or tilt_joint is not revolute, another joint between
  // base_link and an optical frame moves, or base_link has no cylinder collision (the footprint).
  static RobotModel Load(const std::string& urdf_path);

  // Optical frames in the world for a base pose X_WB and joint angles [rad]. The angles are the
  // joints' own: in homemate.urdf tilt_joint turns about -y, so a positive tilt looks up.
  RigidTransform X_WRgb(const RigidTransform& X_WB, double pan_rad, double tilt_rad) const;
  RigidTransform X_WDepth(const RigidTransform& X_WB, double pan_rad, double tilt_rad) const;

  // Joint origins and the RGB optical centre in base_link at zero pan and tilt [m], for
  // kinematic summaries such as the search's camera model.
  Eigen::Vector3d pan_origin_B() const { return X_BPan_.translation(); }
  Eigen::Vector3d tilt_origin_B() const { return (X_BPan_ * X_PanTilt_).translation(); }
  Eigen::Vector3d rgb_origin_B() const { return (X_BPan_ * X_PanTilt_ * X_TiltRgb_).translation(); }
  double base_radius_m() const { return base_radius_m_; }
  double base_height_m() const { return base_height_m_; }
  // Top of the highest box, cylinder or sphere collision geometry at pan = tilt = 0, above
  // base_link [m]: the height of the column the base sweeps, since the mast and head stand above
  // table tops.
  double height_m() const { return height_m_; }
  double pan_min_rad() const { return pan_min_rad_; }
  double pan_max_rad() const { return pan_max_rad_; }
  double tilt_min_rad() const { return tilt_min_rad_; }
  double tilt_max_rad() const { return tilt_max_rad_; }
  // The four limits as a backend reports them.
  HeadLimits head_limits() const {
    return {pan_min_rad_, pan_max_rad_, tilt_min_rad_, tilt_max_rad_};
  }
  const std::string& urdf_path() const { return urdf_path_; }

 private:
  RigidTransform X_BPan_;      // base_link to the pan joint's frame at zero angle
  Eigen::Vector3d pan_axis_;   // unit, in the pan joint's frame
  RigidTransform X_PanTilt_;   // pan child link to the tilt joint's frame at zero angle
  Eigen::Vector3d tilt_axis_;  // unit, in the tilt joint's frame
  RigidTransform X_TiltRgb_;   // tilt child link to the RGB optical frame (fixed chain)
  RigidTransform X_TiltDepth_; // tilt child link to the depth optical frame (fixed chain)
  double base_radius_m_ = 0.25;
  double base_height_m_ = 0.3;
  double height_m_ = 0.3;
  double pan_min_rad_ = 0.0, pan_max_rad_ = 0.0;
  double tilt_min_rad_ = 0.0, tilt_max_rad_ = 0.0;
  std::string urdf_path_;
};

}  // namespace cogrec::sim
