#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sim/kinect_params.h"

namespace cogrec::sim {

// The world frame W: origin at a floor corner of the room, x along the room's width, y along its
// length, z up. All lengths in [m], angles in [deg] in the file and [rad] in code.

struct RoomConfig {
  double width_m = 2.2;   // along x
  double length_m = 3.6;  // along y
  double wall_height_m = 2.4;
  double wall_thickness_m = 0.1;
  std::array<double, 3> floor_rgb{0.55, 0.5, 0.45};
  std::array<double, 3> wall_rgb{0.85, 0.85, 0.8};
};

struct TableConfig {
  std::string name;
  std::array<double, 2> center_m{1.1, 1.8};  // centre of the top, in W
  std::array<double, 3> size_m{0.6, 0.6, 0.73};  // x extent, y extent, height of the top surface
  double yaw_rad = 0.0;
  double top_thickness_m = 0.03;
  std::array<double, 3> rgb{0.6, 0.45, 0.3};
};

// A floor point (x, y) of the world in the table's frame T: origin under the centre of its top,
// x and y along its sides [m].
std::array<double, 2> InTableFrame(const TableConfig& table, double x_W, double y_W);

// Where an object starts: a fixed (x, y, yaw) on a table, a random spot in a region of it, or
// on top of another object.
struct ObjectPlacement {
  std::string table;  // name of the table the object (or the stack it is part of) stands on
  // Fixed: position of the object's base centre in W and its yaw.
  std::optional<std::array<double, 2>> fixed_xy_m;
  double fixed_yaw_rad = 0.0;
  // Region: axis-aligned rectangle in the table's frame (centre offset and size) [m].
  std::array<double, 2> region_center_m{0.0, 0.0};
  std::array<double, 2> region_size_m{0.0, 0.0};
  // Stacked: the object this one is dropped on (named earlier in the world), the offset of its
  // base centre from that object's in the support's own frame [m], and its yaw relative to the
  // support's. Empty `on_object`: the object stands on the table.
  std::string on_object;
  std::array<double, 2> on_offset_m{0.0, 0.0};
  double on_yaw_rad = 0.0;
  bool Stacked() const { return !on_object.empty(); }
};

struct ObjectConfig {
  std::string name;   // instance name, unique in the world (defaults to the model name)
  std::string model;  // catalogue entry
  ObjectPlacement placement;
};

struct LightConfig {
  std::array<double, 3> position_m{1.1, 1.8, 2.3};
  double intensity = 1.0;  // dimensionless; 1 is an ordinary lit room
  std::array<double, 3> rgb{1.0, 1.0, 1.0};
};

struct RobotConfig {
  std::string urdf_path;  // resolved, absolute or relative to the working directory
  double start_x_m = 0.4;
  double start_y_m = 0.4;
  double start_yaw_rad = 0.0;
  double start_pan_rad = 0.0;
  double start_tilt_rad = 0.0;
};

struct WorldConfig {
  std::string file;  // the YAML it was read from
  std::string catalogue_path;
  RoomConfig room;
  std::vector<TableConfig> tables;
  std::vector<ObjectConfig> objects;
  std::vector<LightConfig> lights;
  double ambient = 0.15;  // ambient light level, same units as light intensity
  RobotConfig robot;
  KinectParams kinect;
  unsigned seed = 1;
};

// Loads and validates a world file. Throws InputError naming the file, the key path and the rule
// broken (unknown key, wrong type, out-of-range value, missing file, unknown table or model).
WorldConfig LoadWorldConfig(const std::string& path);

}  // namespace cogrec::sim
