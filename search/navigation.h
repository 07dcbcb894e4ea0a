#pragma once

#include <vector>

#include <Eigen/Core>

#include "search/search_world.h"

namespace cogrec::search {

// A 2D occupancy grid of the room floor (paper section 3.3, "obstacle avoidance"): occupied cells
// from the static layout (tables) and from floor-level obstacles detected in the depth frames,
// then inflated by the robot's radius so that the robot's centre may stand on any free cell.
// Cell (ix, iy) covers [ix, ix + 1) x [iy, iy + 1) * resolution from the room's corner.
class OccupancyGrid2d {
 public:
  OccupancyGrid2d() = default;
  // Throws InputError for a non-positive resolution or radius below zero.
  OccupancyGrid2d(const SearchWorld& world, double resolution_m, double robot_radius_m);

  // Marks the cells holding these floor points (x, y in W) occupied and re-inflates.
  void AddObstaclePoints(const std::vector<Eigen::Vector2d>& points_xy_W);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double resolution_m() const { return resolution_m_; }
  int Index(int ix, int iy) const { return iy * nx_ + ix; }
  Eigen::Vector2d CellCenter(int index) const;
  // The cell containing xy, or -1 outside the room.
  int CellAt(const Eigen::Vector2d& xy_W) const;
  // Free for the robot's centre: inside the room, at least the robot radius from walls, furniture
  // and obstacles.
  bool IsFree(int index) const { return free_[index] != 0; }

  // Grid path lengths [m] from `start` over free cells (8-connected, no corner cutting);
  // +infinity where unreachable. Dijkstra, for reachability and travel costs of all cells at once.
  std::vector<double> DistancesFrom(int start) const;

 private:
  void Inflate();

  double resolution_m_ = 0.05;
  double robot_radius_m_ = 0.25;
  int nx_ = 0, ny_ = 0;
  Eigen::Vector2d room_size_m_ = Eigen::Vector2d::Zero();
  std::vector<Box3d> furniture_;
  std::vector<char> obstacle_;  // raw obstacle cells (from depth), before inflation
  std::vector<char> free_;
};

struct GridPath {
  bool found = false;
  std::vector<int> cells;  // start .. goal
  double length_m = 0.0;
};

// A* over the free cells of `grid` (8-connected, octile heuristic, diagonal moves only when both
// orthogonal neighbours are free). Not found when start or goal is blocked or no path exists.
GridPath FindPath(const OccupancyGrid2d& grid, int start, int goal);

}  // namespace cogrec::search
