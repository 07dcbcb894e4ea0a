#include "recognition/scene_builder.h"

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "tests/recognition/ray_cast_scene.h"

#include "recognition/front_end.h"
#include "recognition/recognizer.h"

namespace cogrec::recognition {
namespace {

// An upright box standing on the table (z = 0 in W) at yaw about +z.
struct OrientedBox {
  Eigen::Vector2d center_xy_W;
  Eigen::Vector3d size;  // width (along yaw), depth, height [m]
  double yaw_rad;
};

// Yaw difference modulo a quarter turn [rad], with width and depth swapped accordingly.
double YawError(double a, double b) {
  const double d = std::remainder(a - b, M_PI / 2.0);
  return std::abs(d);
}

class BoxOnTable : public ::testing::Test {
 protected:
  void SetUp() override {
    box_ = {{0.05, 0.1}, {0.16, 0.08, 0.12}, 30.0 * M_PI / 180.0};
    scene_ = testing::RayCast({testing::StandingBox(box_.center_xy_W, box_.size, box_.yaw_rad)},
                              Eigen::Vector3d(0.2, -0.7, 0.65), Eigen::Vector3d(0.0, 0.1, 0.05),
                              0.6);
  }

  OrientedBox box_;
  testing::SyntheticScene scene_;
};

RecognizerParams TableAtZeroParams() {
  RecognizerParams params;
  params.front_end = testing::TableAtZeroFrontEnd();
  return params;
}

// Absurd readings (a PCD can hold any float; fuzz/recognizer_fuzz fed 1e30 m) change nothing:
// the same box and table as without them, and no point of the table thinned from them.
TEST_F(BoxOnTable, AbsurdlyFarReadingsChangeNothing) {
  const RecognitionResult clean = Recognizer(TableAtZeroParams()).Recognize(
      scene_.cloud, scene_.X_WC, CameraIntrinsics{});
  OrganizedCloud cloud = scene_.cloud;
  int changed = 0;
  for (int i = 0; i < cloud.size(); i += 997) {
    if (!cloud.IsValid(i)) continue;
    cloud.p_C[i] *= 1e30f / cloud.p_C[i].z();  // the same ray, 1e30 m away
    ++changed;
  }
  ASSERT_GT(changed, 50);
  const RecognitionResult far = Recognizer(TableAtZeroParams()).Recognize(
      cloud, scene_.X_WC, CameraIntrinsics{});
  ASSERT_EQ(far.observation.objects.size(), clean.observation.objects.size());
  EXPECT_NEAR((far.observation.objects[0].center_W - clean.observation.objects[0].center_W).norm(),
              0.0, 0.005);
  ASSERT_EQ(far.observation.contexts.size(), 1u);
  for (const Eigen::Vector2d& xy : far.observation.contexts[0].seen_surface_xy_W) {
    EXPECT_LT(xy.norm(), 10.0);
  }
}

TEST_F(BoxOnTable, GivesTheBoxInTheWorld) {
  const RecognitionResult result = Recognizer(TableAtZeroParams()).Recognize(
      scene_.cloud, scene_.X_WC, CameraIntrinsics{});
  ASSERT_EQ(result.observation.objects.size(), 1u);
  EXPECT_TRUE(result.world_known);
  const ObservedObject& object = result.observation.objects[0];
  EXPECT_EQ(object.id, 1);
  EXPECT_EQ(object.context_id, 1);
  EXPECT_NEAR(object.center_W.x(), box_.center_xy_W.x(), 0.01);
  EXPECT_NEAR(object.center_W.y(), box_.center_xy_W.y(), 0.01);
  EXPECT_NEAR(object.center_W.z(), box_.size.z() / 2, 0.01);
  EXPECT_NEAR(object.height_m, box_.size.z(), 0.01);
  EXPECT_LT(YawError(object.yaw_rad, box_.yaw_rad), 5.0 * M_PI / 180.0) << object.yaw_rad;
  EXPECT_GE(object.yaw_rad, -M_PI / 4);
  EXPECT_LT(object.yaw_rad, M_PI / 4);
  // yaw 30 deg lies in [-45, 45): width is along the box's own width.
  EXPECT_NEAR(object.width_m, box_.size.x(), 0.01);
  EXPECT_NEAR(object.depth_m, box_.size.y(), 0.01);
  EXPECT_FALSE(object.occluded);

  ASSERT_EQ(result.observation.contexts.size(), 1u);
  const ContextObservation& table = result.observation.contexts[0];
  EXPECT_GT(table.normal_W.z(), std::cos(0.01));
  EXPECT_NEAR(table.height_m, 0.0, 0.005);
  EXPECT_GE(table.hull_xy_W.size(), 3u);
  // Thinned to one point per square centimetre.
  std::set<std::pair<long, long>> cells;
  for (const Eigen::Vector2d& xy : table.seen_surface_xy_W) {
    EXPECT_TRUE(cells.insert({std::lround(std::floor(xy.x() / 0.01)),
                              std::lround(std::floor(xy.y() / 0.01))})
                    .second);
    EXPECT_LT(std::abs(xy.x()), 0.61);
    EXPECT_LT(std::abs(xy.y()), 0.61);
  }
  EXPECT_GT(table.seen_surface_xy_W.size(), 1000u);

  // segments.png: object 1 on its pixels only.
  ASSERT_EQ(result.segments_image.size(), static_cast<std::size_t>(scene_.cloud.size()));
  int labelled = 0;
  for (std::uint16_t k : result.segments_image) labelled += k == 1;
  EXPECT_EQ(labelled, result.front_end[0].segments[0].point_count);
  ASSERT_EQ(result.timings.size(), 7u);
  EXPECT_EQ(result.timings[0].stage, "contexts");
}

TEST_F(BoxOnTable, WithoutAPoseUsesTheLevelledCameraFrame) {
  const RecognitionResult result =
      Recognizer().Recognize(scene_.cloud, std::nullopt, std::nullopt);
  EXPECT_FALSE(result.world_known);
  ASSERT_EQ(result.observation.objects.size(), 1u);
  ASSERT_EQ(result.observation.contexts.size(), 1u);
  const ObservedObject& object = result.observation.objects[0];
  EXPECT_NEAR(object.height_m, box_.size.z(), 0.01);
  EXPECT_NEAR(object.center_W.z(), box_.size.z() / 2, 0.01);
  EXPECT_NEAR(std::max(object.width_m, object.depth_m), box_.size.x(), 0.01);
  EXPECT_NEAR(std::min(object.width_m, object.depth_m), box_.size.y(), 0.01);
  const ContextObservation& table = result.observation.contexts[0];
  EXPECT_NEAR(table.height_m, 0.0, 1e-6);
  EXPECT_GT(table.normal_W.z(), 1.0 - 1e-9);
  // The camera stands above the table at its true height.
  EXPECT_NEAR(result.observation.X_WC.translation().z(), 0.65, 0.01);
  // Yaw is relative to the camera's x here: the world's yaw less the camera's heading.
  const Eigen::Vector3d x_C_W = scene_.X_WC.linear().col(0);
  const double camera_heading = std::atan2(x_C_W.y(), x_C_W.x());
  EXPECT_LT(YawError(object.yaw_rad, box_.yaw_rad - camera_heading), 5.0 * M_PI / 180.0);
}

TEST(LevelledCameraFrameTest, PutsTheTableAtZeroWithZUp) {
  Context context;
  context.normal_C = Eigen::Vector3d(0.0, -0.8, -0.6);
  context.offset_m = 0.7;
  const RigidTransform X_WC = LevelledCameraFrame(context);
  // A point on the plane is at z = 0; the camera at 0.7 above.
  const Eigen::Vector3d on_plane_C = -0.7 * context.normal_C + Eigen::Vector3d(0.3, 0.0, 0.0);
  EXPECT_NEAR((X_WC * on_plane_C).z(), 0.0, 1e-12);
  EXPECT_NEAR(X_WC.translation().z(), 0.7, 1e-12);
  EXPECT_NEAR((X_WC.linear() * context.normal_C - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((X_WC.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 0.0,
              1e-12);
}

}  // namespace
}  // namespace cogrec::recognition
