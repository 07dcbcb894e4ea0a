// Floor obstacles found in a rendered frame of the room: the table's legs and the walls are, the
// free floor is not.
#include "recognition/floor_obstacles.h"

#include <gtest/gtest.h>

#include "core/input_error.h"

#include "sim/furniture.h"
#include "sim/test_bench.h"

namespace cogrec::recognition {
namespace {

TEST(FloorObstacles, ParamsOutOfRangeNameTheFieldAndAreRefused) {
  std::string error;
  EXPECT_TRUE(FloorObstacleParams{}.IsValid(&error)) << error;
  FloorObstacleParams p;
  p.cell_size_m = 0.0;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error, "cell_size_m: must be a positive number of metres, got 0");
  EXPECT_THROW(FindFloorObstacles(OrganizedCloud{}, RigidTransform::Identity(), p), InputError);
  p = {};
  p.max_height_m = p.min_height_m;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error.rfind("max_height_m: must be greater than min_height_m", 0), 0u) << error;
  p = {};
  p.min_height_m = -0.1;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error, "min_height_m: must be 0 or more, got -0.1");
  p = {};
  p.min_points_per_cell = 0;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_EQ(error, "min_points_per_cell: must be at least 1, got 0");
}

TEST(FloorObstacles, TableLegsAreObstaclesAndTheFreeFloorIsNot) {
  sim::TestBench bench(sim::LoadWorldConfig(std::string(COGREC_SOURCE_DIR) +
                                            "/worlds/homemate_room.yaml"),
                       {});
  const sim::RobotConfig& start = bench.world().robot;
  const sim::SimFrame shot = bench.Capture({start.start_x_m, start.start_y_m, start.start_yaw_rad},
                                           start.start_pan_rad, start.start_tilt_rad);
  const std::vector<Eigen::Vector2d> cells = FindFloorObstacles(CloudFromFrame(shot.frame), shot.frame.X_WC);
  ASSERT_FALSE(cells.empty());
  // Every obstacle cell lies on real furniture (within a cell of a table box or outside the room).
  int on_legs = 0;
  for (const Eigen::Vector2d& cell : cells) {
    bool explained = cell.x() < 0.05 || cell.y() < 0.05 || cell.x() > 2.15 || cell.y() > 3.55;
    for (const sim::FurnitureBox& box : sim::FurnitureBoxes(bench.world())) {
      if (box.name.rfind("table", 0) != 0) continue;
      const Eigen::Vector2d d = cell - box.X_WB.translation().head<2>();
      const bool near = std::abs(d.x()) < box.size_m.x() / 2 + 0.06 &&
                        std::abs(d.y()) < box.size_m.y() / 2 + 0.06;
      explained |= near;
      on_legs += near && box.size_m.x() < 0.1;
    }
    EXPECT_TRUE(explained) << "obstacle cell at " << cell.transpose() << " is on free floor";
  }
  EXPECT_GE(on_legs, 2) << "the legs facing the robot are seen";
}

}  // namespace
}  // namespace cogrec::recognition
