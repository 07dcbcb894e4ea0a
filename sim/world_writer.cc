#include "sim/world_writer.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

// The shortest text that reads back as exactly `value` (0.6, not 0.59999999999999998).
std::string Num(double value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof(text), value).ptr;
  return std::string(text, end);
}

template <std::size_t N>
void Numbers(YAML::Emitter& out, const char* key, const std::array<double, N>& values) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : values) out << Num(v);
  out << YAML::EndSeq;
}

void Room(YAML::Emitter& out, const RoomConfig& room) {
  out << YAML::Key << "room" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "width_m" << YAML::Value << Num(room.width_m);
  out << YAML::Key << "length_m" << YAML::Value << Num(room.length_m);
  out << YAML::Key << "wall_height_m" << YAML::Value << Num(room.wall_height_m);
  out << YAML::Key << "wall_thickness_m" << YAML::Value << Num(room.wall_thickness_m);
  Numbers(out, "floor_rgb", room.floor_rgb);
  Numbers(out, "wall_rgb", room.wall_rgb);
  out << YAML::EndMap;
}

void Table(YAML::Emitter& out, const TableConfig& table) {
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << table.name;
  Numbers(out, "center_m", table.center_m);
  Numbers(out, "size_m", table.size_m);
  out << YAML::Key << "yaw_deg" << YAML::Value << Num(table.yaw_rad * kDegPerRad);
  out << YAML::Key << "top_thickness_m" << YAML::Value << Num(table.top_thickness_m);
  Numbers(out, "rgb", table.rgb);
  out << YAML::EndMap;
}

void Object(YAML::Emitter& out, const ObjectConfig& object) {
  const ObjectPlacement& p = object.placement;
  out << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << object.name;
  out << YAML::Key << "model" << YAML::Value << object.model;
  if (p.Stacked()) {
    out << YAML::Key << "on" << YAML::Value << p.on_object;
    Numbers(out, "offset_m", p.on_offset_m);
    out << YAML::Key << "yaw_deg" << YAML::Value << Num(p.on_yaw_rad * kDegPerRad);
    out << YAML::EndMap;
    return;
  }
  out << YAML::Key << "table" << YAML::Value << p.table;
  if (p.fixed_xy_m) {
    Numbers(out, "xy_m", *p.fixed_xy_m);
    out << YAML::Key << "yaw_deg" << YAML::Value << Num(p.fixed_yaw_rad * kDegPerRad);
  } else {
    out << YAML::Key << "region" << YAML::Value << YAML::Flow << YAML::BeginMap;
    Numbers(out, "center_m", p.region_center_m);
    Numbers(out, "size_m", p.region_size_m);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void Light(YAML::Emitter& out, const LightConfig& light) {
  out << YAML::Flow << YAML::BeginMap;
  Numbers(out, "position_m", light.position_m);
  out << YAML::Key << "intensity" << YAML::Value << Num(light.intensity);
  Numbers(out, "rgb", light.rgb);
  out << YAML::EndMap;
}

void Robot(YAML::Emitter& out, const RobotConfig& robot) {
  out << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "urdf" << YAML::Value
      << std::filesystem::absolute(robot.urdf_path).lexically_normal().string();
  out << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "x_m" << YAML::Value << Num(robot.start_x_m);
  out << YAML::Key << "y_m" << YAML::Value << Num(robot.start_y_m);
  out << YAML::Key << "yaw_deg" << YAML::Value << Num(robot.start_yaw_rad * kDegPerRad);
  out << YAML::EndMap;
  out << YAML::Key << "pan_deg" << YAML::Value << Num(robot.start_pan_rad * kDegPerRad);
  out << YAML::Key << "tilt_deg" << YAML::Value << Num(robot.start_tilt_rad * kDegPerRad);
  out << YAML::EndMap;
}

void Kinect(YAML::Emitter& out, const KinectParams& k) {
  out << YAML::Key << "kinect" << YAML::Value << YAML::BeginMap;
  auto value = [&](const char* key, auto v) {
    if constexpr (std::is_same_v<decltype(v), double>) {
      out << YAML::Key << key << YAML::Value << Num(v);
    } else {
      out << YAML::Key << key << YAML::Value << v;
    }
  };
  value("width", k.width);
  value("height", k.height);
  value("frame_rate_hz", k.frame_rate_hz);
  value("depth_focal_px", k.depth_focal_px);
  value("rgb_focal_px", k.rgb_focal_px);
  value("near_mode", k.near_mode);
  value("min_range_m", k.min_range_m);
  value("max_range_m", k.max_range_m);
  value("near_min_range_m", k.near_min_range_m);
  value("near_max_range_m", k.near_max_range_m);
  value("baseline_m", k.baseline_m);
  value("disparity_subpixels", k.disparity_subpixels);
  value("disparity_offset", k.disparity_offset);
  value("axial_noise_a_m", k.axial_noise_a_m);
  value("axial_noise_b", k.axial_noise_b);
  value("axial_noise_c_m", k.axial_noise_c_m);
  value("axial_noise_grazing", k.axial_noise_grazing);
  value("disparity_noise_px", k.disparity_noise_px);
  value("disparity_noise_correlation_px", k.disparity_noise_correlation_px);
  value("lateral_noise_a_px", k.lateral_noise_a_px);
  value("lateral_noise_b_px", k.lateral_noise_b_px);
  value("max_incidence_deg", k.max_incidence_deg);
  value("shadow_fill_px", k.shadow_fill_px);
  value("registration_gap_fill", k.registration_gap_fill);
  value("rgb_target_level", k.rgb_target_level);
  value("rgb_max_gain", k.rgb_max_gain);
  value("rgb_shot_noise", k.rgb_shot_noise);
  value("rgb_read_noise", k.rgb_read_noise);
  value("rgb_gamma", k.rgb_gamma);
  value("ideal", k.ideal);
  out << YAML::EndMap;
}

}  // namespace

void WriteWorldFile(const WorldConfig& world, const std::string& path,
                    const std::string& comment) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "seed" << YAML::Value << world.seed;
  out << YAML::Key << "catalogue" << YAML::Value
      << std::filesystem::absolute(world.catalogue_path).lexically_normal().string();
  Room(out, world.room);
  out << YAML::Key << "tables" << YAML::Value << YAML::BeginSeq;
  for (const TableConfig& table : world.tables) Table(out, table);
  out << YAML::EndSeq;
  out << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const ObjectConfig& object : world.objects) Object(out, object);
  out << YAML::EndSeq;
  out << YAML::Key << "ambient" << YAML::Value << Num(world.ambient);
  out << YAML::Key << "lights" << YAML::Value << YAML::BeginSeq;
  for (const LightConfig& light : world.lights) Light(out, light);
  out << YAML::EndSeq;
  Robot(out, world.robot);
  Kinect(out, world.kinect);
  out << YAML::EndMap;

  std::ostringstream text;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) text << "# " << line << "\n";
  text << out.c_str() << "\n";
  std::ofstream file(path);
  file << text.str();
  file.close();
  if (!file) throw InputError(path + ": cannot write the world file");
}

}  // namespace cogrec::sim
