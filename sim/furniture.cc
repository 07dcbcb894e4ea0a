#include "sim/furniture.h"

#include <cstdio>

namespace cogrec::sim {
namespace {

// Table legs: 4 cm square, their centres 4 cm in from the top's edges.
constexpr double kLegSideM = 0.04;
constexpr double kFloorThicknessM = 0.02;

RigidTransform Pose(double x, double y, double z, double yaw_rad = 0.0) {
  RigidTransform X = RigidTransform::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

std::string Metres(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

}  // namespace

std::vector<FurnitureBox> FurnitureBoxes(const WorldConfig& world) {
  const RoomConfig& room = world.room;
  const double w = room.width_m, l = room.length_m;
  const double t = room.wall_thickness_m, h = room.wall_height_m;
  std::vector<FurnitureBox> boxes;
  boxes.push_back({"the floor", Pose(w / 2, l / 2, -kFloorThicknessM / 2),
                   {w + 2 * t, l + 2 * t, kFloorThicknessM}, room.floor_rgb});
  boxes.push_back({"the wall at x = 0 m", Pose(-t / 2, l / 2, h / 2), {t, l, h}, room.wall_rgb});
  boxes.push_back({"the wall at x = " + Metres(w) + " m", Pose(w + t / 2, l / 2, h / 2),
                   {t, l, h}, room.wall_rgb});
  boxes.push_back(
      {"the wall at y = 0 m", Pose(w / 2, -t / 2, h / 2), {w + 2 * t, t, h}, room.wall_rgb});
  boxes.push_back({"the wall at y = " + Metres(l) + " m", Pose(w / 2, l + t / 2, h / 2),
                   {w + 2 * t, t, h}, room.wall_rgb});

  for (const TableConfig& table : world.tables) {
    const std::string name = "table '" + table.name + "'";
    const RigidTransform X_WT = Pose(table.center_m[0], table.center_m[1], 0.0, table.yaw_rad);
    const double top_z = table.size_m[2];
    const double leg_height = top_z - table.top_thickness_m;
    boxes.push_back({name, X_WT * Pose(0, 0, top_z - table.top_thickness_m / 2),
                     {table.size_m[0], table.size_m[1], table.top_thickness_m}, table.rgb});
    const std::array<double, 3> leg_rgb{0.8 * table.rgb[0], 0.8 * table.rgb[1],
                                        0.8 * table.rgb[2]};
    for (int sx : {-1, 1}) {
      for (int sy : {-1, 1}) {
        boxes.push_back({name,
                         X_WT * Pose(sx * (table.size_m[0] / 2 - kLegSideM),
                                     sy * (table.size_m[1] / 2 - kLegSideM), leg_height / 2),
                         {kLegSideM, kLegSideM, leg_height}, leg_rgb});
      }
    }
  }
  return boxes;
}

}  // namespace cogrec::sim
