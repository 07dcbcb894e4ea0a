#pragma once

#include <cmath>

#include <Eigen/Core>

#include "core/camera_intrinsics.h"
#include "core/pose.h"

namespace cogrec::search {

// The robot's head kinematics and sensor limits, as the search needs them. The CLI fills it from
// the URDF (models/robot/homemate.urdf); the defaults are the HomeMate robot with a Kinect v1.
//
// Convention: the head pans about the base's +z and then tilts about its own horizontal (left)
// axis; pan 0 and tilt 0 look along the base heading, level. A positive pan turns left, a positive
// tilt raises the view, a negative tilt looks down. The camera frame C is the optical frame:
// x right, y down, z forward.
struct CameraModel {
  // Pan axis in the base frame B (x forward, y left) [m].
  Eigen::Vector2d pan_axis_xy_B = Eigen::Vector2d::Zero();
  // Height of the tilt axis above the floor [m].
  double tilt_axis_height_m = 1.17;
  // Optical centre relative to the tilt axis at zero pan and tilt, in base axes [m]. With the
  // defaults the camera is 1.20 m above the floor at zero tilt.
  Eigen::Vector3d camera_from_tilt_axis_m{0.035, -0.025, 0.03};
  double pan_min_rad = -170.0 * M_PI / 180.0;
  double pan_max_rad = 170.0 * M_PI / 180.0;
  double tilt_min_rad = -60.0 * M_PI / 180.0;
  double tilt_max_rad = 30.0 * M_PI / 180.0;
  // Full fields of view [rad]: Kinect v1, f = 525 px on 640 x 480.
  double fov_h_rad = 58.5 * M_PI / 180.0;
  double fov_v_rad = 45.6 * M_PI / 180.0;
  // Depth range the recognizer can use [m].
  double min_range_m = kKinectMinRangeM;
  double max_range_m = kKinectMaxRangeM;
  // Robot base radius [m], inflated around obstacles for navigation.
  double base_radius_m = 0.25;

  // Camera height above the floor at zero tilt [m].
  double CameraHeightM() const { return tilt_axis_height_m + camera_from_tilt_axis_m.z(); }
};

// X_WC: the optical frame in W for the base at `base` and the head at (pan, tilt) [rad].
RigidTransform CameraPoseInWorld(const CameraModel& model, const BasePose2d& base, double pan_rad,
                                 double tilt_rad);

// Angles of a point in the camera frame [rad] (paper section 3.3): horizontal = atan2(x, z),
// vertical = atan2(y, z) (positive below the optical axis), and the distance to the camera [m].
struct ViewAngles {
  double horizontal_rad = 0.0;
  double vertical_rad = 0.0;
  double distance_m = 0.0;
  bool in_front = false;  // z > 0 in C
};
ViewAngles ComputeViewAngles(const RigidTransform& X_WC, const Eigen::Vector3d& p_W);

// Whether p_W is in the field of view: in front of the camera with |horizontal| <= fov_h / 2 and
// |vertical| <= fov_v / 2. Range is not checked.
bool InFieldOfView(const CameraModel& model, const RigidTransform& X_WC,
                   const Eigen::Vector3d& p_W);

// In the field of view and between the minimum and maximum detectable distance.
bool InViewAndRange(const CameraModel& model, const RigidTransform& X_WC,
                    const Eigen::Vector3d& p_W);

// Angle of the line of sight onto p_W below the horizontal [rad]: 0 when the camera looks at it
// level, pi/2 straight from above. The detection model's "viewing angle".
double ViewingAngleRad(const Eigen::Vector3d& camera_W, const Eigen::Vector3d& p_W);

}  // namespace cogrec::search
