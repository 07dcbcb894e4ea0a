#include "search/camera_model.h"

#include <cmath>

namespace cogrec::search {

RigidTransform CameraPoseInWorld(const CameraModel& model, const BasePose2d& base, double pan_rad,
                                 double tilt_rad) {
  const RigidTransform X_WB = base.ToTransform();
  RigidTransform X_BT = RigidTransform::Identity();
  X_BT.translation() = Eigen::Vector3d(model.pan_axis_xy_B.x(), model.pan_axis_xy_B.y(),
                                       model.tilt_axis_height_m);
  // Rotation about -y by tilt: a positive tilt raises the forward axis.
  X_BT.linear() = (Eigen::AngleAxisd(pan_rad, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(-tilt_rad, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  RigidTransform X_TC = RigidTransform::Identity();
  X_TC.translation() = model.camera_from_tilt_axis_m;
  // Optical axes in the head frame: x_C = -y_T (right), y_C = -z_T (down), z_C = x_T (forward).
  Eigen::Matrix3d R_TC;
  R_TC << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  X_TC.linear() = R_TC;
  return X_WB * X_BT * X_TC;
}

ViewAngles ComputeViewAngles(const RigidTransform& X_WC, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = X_WC.inverse() * p_W;
  ViewAngles angles;
  angles.horizontal_rad = std::atan2(p_C.x(), p_C.z());
  angles.vertical_rad = std::atan2(p_C.y(), p_C.z());
  angles.distance_m = p_C.norm();
  angles.in_front = p_C.z() > 0.0;
  return angles;
}

bool InFieldOfView(const CameraModel& model, const RigidTransform& X_WC,
                   const Eigen::Vector3d& p_W) {
  const ViewAngles a = ComputeViewAngles(X_WC, p_W);
  return a.in_front && std::abs(a.horizontal_rad) <= 0.5 * model.fov_h_rad &&
         std::abs(a.vertical_rad) <= 0.5 * model.fov_v_rad;
}

bool InViewAndRange(const CameraModel& model, const RigidTransform& X_WC,
                    const Eigen::Vector3d& p_W) {
  const double distance = (p_W - X_WC.translation()).norm();
  return distance >= model.min_range_m && distance <= model.max_range_m &&
         InFieldOfView(model, X_WC, p_W);
}

double ViewingAngleRad(const Eigen::Vector3d& camera_W, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d v = camera_W - p_W;
  return std::atan2(v.z(), v.head<2>().norm());
}

}  // namespace cogrec::search
