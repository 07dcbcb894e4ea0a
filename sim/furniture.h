#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "sim/world_config.h"

namespace cogrec::sim {

// One static box of the room: the floor, a wall, a table top or a table leg. Physics collides
// with these and the renderer draws them, so both see the same furniture.
struct FurnitureBox {
  // What a collision with it reports: "the floor", "the wall at x = 0 m", "table 'table'".
  std::string name;
  RigidTransform X_WB = RigidTransform::Identity();  // the box's centre and axes in the world
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();   // full extents along the box's axes
  std::array<double, 3> rgb{0.5, 0.5, 0.5};
};

// The furniture of `world`, in a fixed order: the floor; the walls at x = 0, x = width, y = 0,
// y = length (outside the room's rectangle); then each table's top and four legs.
std::vector<FurnitureBox> FurnitureBoxes(const WorldConfig& world);

}  // namespace cogrec::sim
