#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "recognition/cloud_io.h"

namespace cogrec::recognition {

struct FloorObstacleParams {
  double min_height_m = 0.05;    // above the floor: lower readings are the floor itself
  double max_height_m = 1.3;     // the robot's height: anything higher cannot block it
  double cell_size_m = 0.05;     // floor cells [m/cell]
  int min_points_per_cell = 10;  // fewer is noise

  // False, with "field: rule, got value", when a value is out of range: heights 0 <= min < max,
  // a positive cell size, at least one point a cell.
  bool IsValid(std::string* error) const;
};

// Floor cells (x, y in W, cell centres) holding points of `cloud` between min and max height
// above the floor z = 0 of W: legs, walls, table tops, boxes on the floor. X_WC: the camera in W.
// Deterministic order (by cell index). Throws InputError for params that are not IsValid.
std::vector<Eigen::Vector2d> FindFloorObstacles(const OrganizedCloud& cloud,
                                                const RigidTransform& X_WC,
                                                const FloorObstacleParams& params = {});

}  // namespace cogrec::recognition
