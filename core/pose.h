#pragma once

#include <Eigen/Geometry>

namespace cogrec {

// Poses use monogram notation: X_WC is frame C expressed in frame W, and X_AB * X_BC = X_AC.
using RigidTransform = Eigen::Isometry3d;

// A planar robot base pose in the world (room) frame: position [m], heading [rad] about +z.
struct BasePose2d {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  RigidTransform ToTransform() const {
    RigidTransform X_WB = RigidTransform::Identity();
    X_WB.translation() = Eigen::Vector3d(x_m, y_m, 0.0);
    X_WB.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return X_WB;
  }
};

}  // namespace cogrec
