#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "search/camera_model.h"
#include "search/navigation.h"
#include "search/search_space.h"

namespace cogrec::search {

struct ActionSpaceParams {
  double cell_size_m = 0.05;  // floor cells the robot can stand on [m/cell]
  // Head configurations tried at each standing cell, relative to the base heading [rad]; the base
  // faces the centre of Ω. Each must lie within the camera model's limits.
  std::vector<double> pans_rad = {-35 * M_PI / 180, -25 * M_PI / 180, -15 * M_PI / 180,
                                  -5 * M_PI / 180,  5 * M_PI / 180,   15 * M_PI / 180,
                                  25 * M_PI / 180,  35 * M_PI / 180};
  std::vector<double> tilts_rad = {-10 * M_PI / 180, -25 * M_PI / 180, -40 * M_PI / 180};
};

// One action s = (standing cell, pan, tilt, recognition algorithm) (paper section 3.2).
struct Action {
  int standing = -1;  // index into ActionSpace::cells()
  BasePose2d base;    // the standing cell's centre, facing Ω
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  std::string algorithm;
};

// Ψ (paper section 3.1): floor cells where the robot can stand — inside the room, free of
// furniture and obstacles with the robot's radius inflated, reachable from the robot's position,
// and with some cell of Ω's bounding box between the minimum and maximum detectable distance of
// the camera.
class ActionSpace {
 public:
  struct Cell {
    int grid_cell = -1;  // in the occupancy grid
    Eigen::Vector2d xy_W = Eigen::Vector2d::Zero();
    double heading_rad = 0.0;  // facing Ω's centre
    double travel_m = 0.0;     // grid path length from the robot
    Eigen::Vector3d camera_W = Eigen::Vector3d::Zero();  // optical centre at pan 0, tilt 0
  };

  ActionSpace() = default;
  static ActionSpace Build(const OccupancyGrid2d& grid, const Eigen::Vector2d& robot_xy_W,
                           const SearchSpace& space, const CameraModel& camera);

  bool empty() const { return cells_.empty(); }
  const std::vector<Cell>& cells() const { return cells_; }
  // Index into cells() of a grid cell, or -1 when that cell is not in Ψ.
  int FindGridCell(int grid_cell) const;

 private:
  std::vector<Cell> cells_;
  std::vector<int> index_of_grid_cell_;
};

// Pan and tilt [rad] that aim the camera at target_W from a base pose, clamped to the limits.
void AimAt(const CameraModel& camera, const BasePose2d& base, const Eigen::Vector3d& target_W,
           double* pan_rad, double* tilt_rad);

}  // namespace cogrec::search
