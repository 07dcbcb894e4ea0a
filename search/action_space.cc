#include "search/action_space.h"

#include <algorithm>
#include <cmath>

namespace cogrec::search {

ActionSpace ActionSpace::Build(const OccupancyGrid2d& grid, const Eigen::Vector2d& robot_xy_W,
                               const SearchSpace& space, const CameraModel& camera) {
  ActionSpace actions;
  actions.index_of_grid_cell_.assign(static_cast<std::size_t>(grid.nx() * grid.ny()), -1);
  if (space.empty()) return actions;
  const std::vector<double> travel = grid.DistancesFrom(grid.CellAt(robot_xy_W));
  const Eigen::Vector3d center = space.Center();
  const Eigen::Vector3d lo = space.min_W(), hi = space.max_W();
  for (int i = 0; i < grid.nx() * grid.ny(); ++i) {
    if (!grid.IsFree(i) || !std::isfinite(travel[i])) continue;
    Cell cell;
    cell.grid_cell = i;
    cell.xy_W = grid.CellCenter(i);
    cell.heading_rad = std::atan2(center.y() - cell.xy_W.y(), center.x() - cell.xy_W.x());
    cell.travel_m = travel[i];
    cell.camera_W =
        CameraPoseInWorld(camera, {cell.xy_W.x(), cell.xy_W.y(), cell.heading_rad}, 0.0, 0.0)
            .translation();
    // Nearest and farthest points of Ω's bounds from the camera.
    const Eigen::Vector3d nearest = cell.camera_W.cwiseMax(lo).cwiseMin(hi);
    const Eigen::Vector3d farthest((cell.camera_W.x() < center.x() ? hi : lo).x(),
                                   (cell.camera_W.y() < center.y() ? hi : lo).y(),
                                   (cell.camera_W.z() < center.z() ? hi : lo).z());
    if ((nearest - cell.camera_W).norm() > camera.max_range_m ||
        (farthest - cell.camera_W).norm() < camera.min_range_m) {
      continue;
    }
    actions.index_of_grid_cell_[i] = static_cast<int>(actions.cells_.size());
    actions.cells_.push_back(cell);
  }
  return actions;
}

int ActionSpace::FindGridCell(int grid_cell) const {
  if (grid_cell < 0 || grid_cell >= static_cast<int>(index_of_grid_cell_.size())) return -1;
  return index_of_grid_cell_[grid_cell];
}

void AimAt(const CameraModel& camera, const BasePose2d& base, const Eigen::Vector3d& target_W,
           double* pan_rad, double* tilt_rad) {
  const Eigen::Vector3d head =
      CameraPoseInWorld(camera, base, 0.0, 0.0).translation();
  const Eigen::Vector3d v = target_W - head;
  double pan = std::atan2(v.y(), v.x()) - base.yaw_rad;
  pan = std::remainder(pan, 2.0 * M_PI);
  *pan_rad = std::clamp(pan, camera.pan_min_rad, camera.pan_max_rad);
  *tilt_rad = std::clamp(std::atan2(v.z(), v.head<2>().norm()), camera.tilt_min_rad,
                         camera.tilt_max_rad);
}

}  // namespace cogrec::search
