// Ψ holds no cell inside furniture or unreachable; A* paths never cross inflated obstacles.
#include <cmath>

#include <gtest/gtest.h>

#include "search/action_space.h"
#include "search/navigation.h"

namespace cogrec::search {
namespace {

// Distance from xy to the table's footprint.
double DistanceToTable(const TableLayout& table, const Eigen::Vector2d& xy) {
  const Eigen::Vector2d d = (xy - table.center_xy_W).cwiseAbs() - 0.5 * table.size_xy_m;
  return d.cwiseMax(0.0).norm();
}

TEST(SearchActionSpaceTest, NoCellInsideFurnitureOrUnreachable) {
  const SearchWorld world = PaperRoom();
  const CameraModel camera;
  OccupancyGrid2d grid(world, 0.05, camera.base_radius_m);
  // A wall of obstacles across the room at y = 0.9 cuts off the robot's corner from the rest.
  std::vector<Eigen::Vector2d> wall;
  for (double x = 0.0; x <= 2.2; x += 0.02) wall.push_back({x, 0.9});
  grid.AddObstaclePoints(wall);
  const SearchSpace space = SearchSpace::Build(world, {"t", {{0, 1.0}}}, {});
  const ActionSpace actions = ActionSpace::Build(grid, {1.8, 3.2}, space, camera);
  ASSERT_FALSE(actions.empty());
  for (const ActionSpace::Cell& cell : actions.cells()) {
    EXPECT_GE(DistanceToTable(world.tables[0], cell.xy_W), camera.base_radius_m);
    EXPECT_GE(cell.xy_W.y(), 0.9 + camera.base_radius_m - 0.05) << "behind the wall";
    EXPECT_TRUE(std::isfinite(cell.travel_m));
    EXPECT_GE(cell.xy_W.minCoeff(), camera.base_radius_m);
  }
  // From inside the cut-off strip only the strip is reachable: it is too far from nothing, but
  // no cell beyond the wall may appear.
  const ActionSpace strip = ActionSpace::Build(grid, {1.1, 0.4}, space, camera);
  for (const ActionSpace::Cell& cell : strip.cells()) EXPECT_LT(cell.xy_W.y(), 0.9);
}

TEST(SearchActionSpaceTest, CellsTooNearTheTableForTheMinimumRangeAreStillKeptIfSomeCellIsInRange) {
  const SearchWorld world = PaperRoom();
  const CameraModel camera;
  const OccupancyGrid2d grid(world, 0.05, camera.base_radius_m);
  const SearchSpace space = SearchSpace::Build(world, {"t", {{0, 1.0}}}, {});
  const ActionSpace actions = ActionSpace::Build(grid, {0.3, 0.3}, space, camera);
  // The whole free floor is within 4 m of the table and at least 0.8 m from its far edge.
  int free = 0;
  for (int i = 0; i < grid.nx() * grid.ny(); ++i) free += grid.IsFree(i);
  EXPECT_EQ(static_cast<int>(actions.cells().size()), free);
}

TEST(SearchNavigationTest, AStarPathsNeverCrossInflatedObstacles) {
  const SearchWorld world = PaperRoom();
  OccupancyGrid2d grid(world, 0.05, 0.25);
  std::vector<Eigen::Vector2d> obstacles;
  for (double x = 0.0; x <= 1.5; x += 0.02) obstacles.push_back({x, 1.0});
  for (double x = 0.7; x <= 2.2; x += 0.02) obstacles.push_back({x, 2.7});
  grid.AddObstaclePoints(obstacles);
  const int start = grid.CellAt({0.3, 0.3});
  const int goal = grid.CellAt({0.3, 3.3});
  const GridPath path = FindPath(grid, start, goal);
  ASSERT_TRUE(path.found);
  EXPECT_EQ(path.cells.front(), start);
  EXPECT_EQ(path.cells.back(), goal);
  double length = 0.0;
  for (std::size_t i = 0; i < path.cells.size(); ++i) {
    const Eigen::Vector2d c = grid.CellCenter(path.cells[i]);
    ASSERT_TRUE(grid.IsFree(path.cells[i]));
    // The robot's disc stays clear of the table and of every obstacle point.
    EXPECT_GE(DistanceToTable(world.tables[0], c), 0.25 - 1e-9);
    for (const auto& o : obstacles) EXPECT_GE((c - o).norm(), 0.25 - 0.025 * M_SQRT2);
    if (i > 0) {
      const Eigen::Vector2d step = c - grid.CellCenter(path.cells[i - 1]);
      EXPECT_LE(step.norm(), 0.05 * M_SQRT2 + 1e-9);
      length += step.norm();
    }
  }
  EXPECT_NEAR(path.length_m, length, 1e-9);
  // It must go around both walls: much longer than the straight 3 m.
  EXPECT_GT(path.length_m, 4.0);
  // The Dijkstra field agrees with A*.
  EXPECT_NEAR(grid.DistancesFrom(start)[goal], path.length_m, 1e-9);
}

TEST(SearchNavigationTest, BlockedGoalHasNoPath) {
  OccupancyGrid2d grid(PaperRoom(), 0.05, 0.25);
  std::vector<Eigen::Vector2d> wall;
  for (double x = 0.0; x <= 2.2; x += 0.02) wall.push_back({x, 0.9});
  grid.AddObstaclePoints(wall);
  EXPECT_FALSE(FindPath(grid, grid.CellAt({0.3, 0.3}), grid.CellAt({0.3, 3.3})).found);
  EXPECT_FALSE(FindPath(grid, grid.CellAt({0.3, 0.3}), grid.CellAt({1.1, 1.8})).found);
}

}  // namespace
}  // namespace cogrec::search
