// What the search is told about the world and the robot agrees with the bench's own files.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/camera_intrinsics.h"
#include "errand/scenario_run.h"
#include "search/camera_model.h"
#include "sim/catalogue.h"
#include "sim/robot_model.h"
#include "sim/world_config.h"

namespace cogrec::errand {
namespace {

const std::string kRoom = std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room.yaml";

TEST(SearchInputsTest, CameraModelReproducesTheUrdfCameraPose) {
  const sim::WorldConfig world = sim::LoadWorldConfig(kRoom);
  const sim::RobotModel robot = sim::RobotModel::Load(world.robot.urdf_path);
  const search::CameraModel camera = CameraModelOf(robot, CameraIntrinsics{}, 0.8, 4.0);
  EXPECT_NEAR(camera.pan_min_rad, robot.pan_min_rad(), 1e-12);
  EXPECT_NEAR(camera.tilt_max_rad, robot.tilt_max_rad(), 1e-12);
  EXPECT_NEAR(camera.fov_h_rad, 2.0 * std::atan(320.0 / 525.0), 1e-12);
  const BasePose2d base{0.7, 1.1, 0.4};
  for (double pan = robot.pan_min_rad(); pan <= robot.pan_max_rad(); pan += 0.5) {
    for (double tilt = robot.tilt_min_rad(); tilt <= robot.tilt_max_rad(); tilt += 0.2) {
      const RigidTransform a = search::CameraPoseInWorld(camera, base, pan, tilt);
      const RigidTransform b = robot.X_WRgb(base.ToTransform(), pan, tilt);
      EXPECT_LT((a.translation() - b.translation()).norm(), 1e-6) << pan << " " << tilt;
      EXPECT_LT((a.linear() - b.linear()).norm(), 1e-6) << pan << " " << tilt;
    }
  }
}

TEST(SearchInputsTest, TablesAndTargetContextsComeFromTheWorldAndCatalogue) {
  const sim::WorldConfig world = sim::LoadWorldConfig(kRoom);
  const search::SearchWorld search_world = SearchWorldOf(world);
  EXPECT_EQ(search_world.room_size_m, Eigen::Vector2d(2.2, 3.6));
  ASSERT_EQ(search_world.tables.size(), 1u);
  EXPECT_NEAR(search_world.tables[0].top_height_m, 0.73, 1e-12);
  EXPECT_EQ(search_world.tables[0].center_xy_W, Eigen::Vector2d(1.1, 1.8));
  const search::TargetPrior target =
      TargetPriorOf(world, sim::LoadCatalogue(world.catalogue_path), "yellow_cup");
  ASSERT_EQ(target.contexts.size(), 1u);
  EXPECT_EQ(target.contexts[0].table_id, 0);
}

}  // namespace
}  // namespace cogrec::errand
