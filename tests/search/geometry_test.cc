// CameraPoseInWorld and the field-of-view test against hand-computed angles.
#include <cmath>

#include <gtest/gtest.h>

#include "search/camera_model.h"

namespace cogrec::search {
namespace {

constexpr double kDeg = M_PI / 180.0;

CameraModel OnAxisCamera() {
  CameraModel camera;
  camera.camera_from_tilt_axis_m = {0.0, 0.0, 0.0};
  camera.tilt_axis_height_m = 1.2;
  return camera;
}

TEST(SearchCameraPoseTest, ZeroPanTiltLooksAlongTheHeadingLevel) {
  const RigidTransform X_WC = CameraPoseInWorld(OnAxisCamera(), {1.0, 2.0, 0.0}, 0.0, 0.0);
  EXPECT_TRUE(X_WC.translation().isApprox(Eigen::Vector3d(1.0, 2.0, 1.2)));
  EXPECT_TRUE(X_WC.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));   // z_C forward
  EXPECT_TRUE(X_WC.linear().col(0).isApprox(-Eigen::Vector3d::UnitY()));  // x_C right
  EXPECT_TRUE(X_WC.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ()));  // y_C down
}

TEST(SearchCameraPoseTest, PanLeftAndTiltDown) {
  const RigidTransform X_WC =
      CameraPoseInWorld(OnAxisCamera(), {0.0, 0.0, 0.0}, 90.0 * kDeg, -30.0 * kDeg);
  const Eigen::Vector3d forward = X_WC.linear().col(2);
  EXPECT_NEAR(forward.x(), 0.0, 1e-12);
  EXPECT_NEAR(forward.y(), std::cos(30.0 * kDeg), 1e-12);
  EXPECT_NEAR(forward.z(), -0.5, 1e-12);
  // The optical x axis stays horizontal under tilt.
  EXPECT_NEAR(X_WC.linear().col(0).z(), 0.0, 1e-12);
}

TEST(SearchCameraPoseTest, DefaultHeadHasTheUrdfLeverArm) {
  const CameraModel camera;
  EXPECT_NEAR(camera.CameraHeightM(), 1.20, 1e-12);
  const RigidTransform X_WC = CameraPoseInWorld(camera, {0.0, 0.0, 0.0}, 0.0, 0.0);
  EXPECT_TRUE(X_WC.translation().isApprox(Eigen::Vector3d(0.035, -0.025, 1.20)));
}

TEST(SearchFieldOfViewTest, HandComputedAngles) {
  const CameraModel camera = OnAxisCamera();
  const RigidTransform X_WC = CameraPoseInWorld(camera, {0.0, 0.0, 0.0}, 0.0, 0.0);
  // 2 m ahead, 1 m to the right, 0.5 m down: horizontal atan(1/2), vertical atan(0.5/2).
  const ViewAngles a = ComputeViewAngles(X_WC, {2.0, -1.0, 0.7});
  EXPECT_NEAR(a.horizontal_rad, std::atan(0.5), 1e-12);
  EXPECT_NEAR(a.vertical_rad, std::atan(0.25), 1e-12);
  EXPECT_NEAR(a.distance_m, std::sqrt(4.0 + 1.0 + 0.25), 1e-12);
  EXPECT_TRUE(a.in_front);
  // 26.6 deg horizontal < 29.25, 14 deg vertical < 22.8: in view.
  EXPECT_TRUE(InFieldOfView(camera, X_WC, {2.0, -1.0, 0.7}));
  // Horizontal atan(1.2 / 2) = 31 deg > 29.25: out.
  EXPECT_FALSE(InFieldOfView(camera, X_WC, {2.0, 1.2, 1.2}));
  // Vertical atan(0.9 / 2) = 24.2 deg > 22.8: out; 0.8 -> 21.8 deg: in.
  EXPECT_FALSE(InFieldOfView(camera, X_WC, {2.0, 0.0, 0.3}));
  EXPECT_TRUE(InFieldOfView(camera, X_WC, {2.0, 0.0, 0.4}));
  // Behind the camera.
  EXPECT_FALSE(InFieldOfView(camera, X_WC, {-2.0, 0.0, 1.2}));
  // Range: 0.4 m ahead is in view but nearer than 0.45 m; 0.6 m is in range.
  EXPECT_TRUE(InFieldOfView(camera, X_WC, {0.4, 0.0, 1.2}));
  EXPECT_FALSE(InViewAndRange(camera, X_WC, {0.4, 0.0, 1.2}));
  EXPECT_TRUE(InViewAndRange(camera, X_WC, {0.6, 0.0, 1.2}));
  EXPECT_FALSE(InViewAndRange(camera, X_WC, {4.5, 0.0, 1.2}));
}

TEST(SearchFieldOfViewTest, TiltedCameraSeesTheTableBelow) {
  const CameraModel camera = OnAxisCamera();
  // Looking 30 deg down: a point 1 m ahead, 0.577 m below is on the optical axis.
  const RigidTransform X_WC = CameraPoseInWorld(camera, {0.0, 0.0, 0.0}, 0.0, -30.0 * kDeg);
  const ViewAngles a = ComputeViewAngles(X_WC, {1.0, 0.0, 1.2 - std::tan(30.0 * kDeg)});
  EXPECT_NEAR(a.horizontal_rad, 0.0, 1e-12);
  EXPECT_NEAR(a.vertical_rad, 0.0, 1e-12);
  // A level point 1 m ahead is 30 deg above the axis: out of the 22.8 deg half field.
  EXPECT_FALSE(InFieldOfView(camera, X_WC, {1.0, 0.0, 1.2}));
}

TEST(SearchViewingAngleTest, LevelAndFromAbove) {
  EXPECT_NEAR(ViewingAngleRad({0, 0, 1}, {2, 0, 1}), 0.0, 1e-12);
  EXPECT_NEAR(ViewingAngleRad({0, 0, 2}, {1, 0, 1}), 45.0 * kDeg, 1e-12);
}

}  // namespace
}  // namespace cogrec::search
